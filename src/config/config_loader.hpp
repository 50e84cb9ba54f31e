// Reads, validates and describes the daemon's YAML configuration.
//
// Errors name the file, the line, the key path and what was expected, e.g.
//   config/site.yaml:12: preprocess.voxel_leaf: expected a number in [0.01, 2] (m), got -1
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "config/daemon_config.hpp"

namespace rt {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Name used in messages for the configuration compiled into the binary.
inline constexpr const char* kEmbeddedConfigName = "<embedded default>";

// The default configuration compiled into the binary (config/default.yaml).
const std::string& embedded_default_config();

// Parses YAML text. `name` is used in messages (the file path). `overrides`
// are "key.path=value" strings from --set, applied on top. Throws ConfigError
// listing every problem found.
DaemonConfig parse_config(const std::string& yaml_text, const std::string& name, const std::vector<std::string>& overrides = {});

// Reads and parses a file (empty path = the embedded default).
DaemonConfig load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// One line per leaf key: path, value as YAML text, and whether it may change live.
struct FlatEntry {
  std::string path;
  std::string value;
  bool live = false;
};
std::vector<FlatEntry> flatten_config(const DaemonConfig& config);

// The effective configuration as YAML text (every key, with defaults).
// `notes`: a comment after the value of each key path named (where a value
// came from, for --print-config).
std::string dump_config(const DaemonConfig& config, const std::map<std::string, std::string>& notes = {});

// FNV-1a 64 of the effective configuration, 16 hex digits.
std::string config_hash(const DaemonConfig& config);

// Keys whose value differs between a and b and that cannot change live.
std::vector<std::string> restart_only_changes(const DaemonConfig& a, const DaemonConfig& b);

// `running` with every live key taken from `next` (SIGHUP): restart-only keys
// keep their running values.
DaemonConfig merge_live_changes(const DaemonConfig& running, const DaemonConfig& next);

// A Markdown table of every key: path, type, default, unit, range, live, meaning.
std::string config_reference_markdown();

}  // namespace rt
