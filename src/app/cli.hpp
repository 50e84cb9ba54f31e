// The command-line options the programs share, and loading their configuration.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"

namespace rt::app {

// A configuration file and the overrides of its keys.
struct ConfigArgs {
  std::string path;                    // empty: the embedded configuration
  std::vector<std::string> overrides;  // key.path=value, applied in order
};

// -c,--config FILE, with the program's own help text.
void add_config_option(CLI::App& app, ConfigArgs& args, const std::string& help);
// --set key.path=value (repeatable).
void add_set_option(CLI::App& app, ConfigArgs& args);
// --domain N: the DDS domain id, over the configuration's dds.domain_id.
void add_domain_option(CLI::App& app, int& domain, const std::string& help = "DDS domain id (overrides the config)");
// --version: the caller prints "PROGRAM VERSION" and exits 0 when it is set.
void add_version_flag(CLI::App& app, bool& version);

// The configuration of `args`, or nullopt after printing "PROGRAM: <the
// loader's message, naming the file, key and expected value>" on stderr.
std::optional<DaemonConfig> load_config_or_report(const std::string& program, const ConfigArgs& args);

// dds.domain_id replaced by `domain` when it is a domain id (>= 0).
void apply_domain(DaemonConfig& config, int domain) noexcept;

// The project's version, as --version prints it.
const char* version() noexcept;

}  // namespace rt::app
