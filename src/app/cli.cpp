#include "app/cli.hpp"

#include <iostream>

#include "config/config_loader.hpp"

#ifndef RT_VERSION
#error "RT_VERSION is defined by src/app/CMakeLists.txt"
#endif

namespace rt::app {

void add_config_option(CLI::App& app, ConfigArgs& args, const std::string& help) {
  app.add_option("-c,--config", args.path, help);
}

void add_set_option(CLI::App& app, ConfigArgs& args) {
  app.add_option("--set", args.overrides, "override a key: --set preprocess.voxel_leaf=0.2 (repeatable)");
}

void add_domain_option(CLI::App& app, int& domain, const std::string& help) { app.add_option("--domain", domain, help); }

void add_version_flag(CLI::App& app, bool& version) { app.add_flag("--version", version, "print the version and exit"); }

std::optional<DaemonConfig> load_config_or_report(const std::string& program, const ConfigArgs& args) {
  try {
    return load_config(args.path, args.overrides);
  } catch (const ConfigError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return std::nullopt;
  }
}

void apply_domain(DaemonConfig& config, int domain) noexcept {
  if (domain >= 0) config.dds.domain_id = domain;
}

const char* version() noexcept { return RT_VERSION; }

}  // namespace rt::app
