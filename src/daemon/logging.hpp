// Log set-up: spdlog to stderr; with syslog priority prefixes ("<4>...") when
// run by systemd (JOURNAL_STREAM is set), so the journal keeps the levels.
#pragma once

#include <chrono>
#include <string>

namespace rt {

void setup_logging(const std::string& level);
// Changes the level (SIGHUP). Returns false for an unknown level name.
bool set_log_level(const std::string& level);

}  // namespace rt
