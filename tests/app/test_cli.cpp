// The options every program shares (src/app/cli.hpp), parsed by CLI11 as the
// programs parse them, and the configuration loaded from a real file.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.hpp"

namespace {

// Parses `args` (without the program name) into a CLI::App built with the shared options.
struct Parsed {
  rt::app::ConfigArgs config;
  int domain = -1;
  bool version = false;
};

Parsed parse(std::vector<std::string> args) {
  CLI::App app{"test"};
  Parsed p;
  rt::app::add_config_option(app, p.config, "config file");
  rt::app::add_set_option(app, p.config);
  rt::app::add_domain_option(app, p.domain);
  rt::app::add_version_flag(app, p.version);
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  app.parse(args);
  return p;
}

// A file in the test's temporary folder, removed at the end of the scope.
struct TempFile {
  explicit TempFile(const std::string& text)
      : path(std::filesystem::temp_directory_path() / ("rt_test_app_" + std::to_string(::getpid()) + ".yaml")) {
    std::ofstream(path) << text;
  }
  ~TempFile() { std::filesystem::remove(path); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  std::filesystem::path path;
};

}  // namespace

TEST_CASE("the shared options parse the config file, repeated --set, --domain and --version", "[app]") {
  const auto p = parse({"-c", "site.yaml", "--set", "a.b=1", "--set", "c.d=two", "--domain", "42", "--version"});
  CHECK(p.config.path == "site.yaml");
  CHECK(p.config.overrides == std::vector<std::string>{"a.b=1", "c.d=two"});
  CHECK(p.domain == 42);
  CHECK(p.version);
  const auto q = parse({"--config", "other.yaml"});
  CHECK(q.config.path == "other.yaml");
  CHECK(q.config.overrides.empty());
  CHECK(q.domain == -1);
  CHECK_FALSE(q.version);
  CHECK_THROWS_AS(parse({"--domain", "not-a-number"}), CLI::ParseError);
}

TEST_CASE("a configuration file loads with its overrides applied in order", "[app]") {
  const TempFile file("node: {id: pole-3}\ndds: {domain_id: 5}\n");
  const rt::app::ConfigArgs args{file.path.string(), {"dds.domain_id=9", "node.id=pole-4"}};
  const auto c = rt::app::load_config_or_report("test_app", args);
  REQUIRE(c.has_value());
  CHECK(c->node.id == "pole-4");
  CHECK(c->dds.domain_id == 9);
}

TEST_CASE("a bad configuration is reported with the program's name and the key", "[app]") {
  const TempFile file("dds: {domain_id: seven}\n");
  std::ostringstream err;
  auto* old = std::cerr.rdbuf(err.rdbuf());
  const auto c = rt::app::load_config_or_report("roadside-x", {file.path.string(), {}});
  std::cerr.rdbuf(old);
  CHECK_FALSE(c.has_value());
  const std::string msg = err.str();
  CHECK(msg.rfind("roadside-x: ", 0) == 0);
  CHECK(msg.find("domain_id") != std::string::npos);
}

TEST_CASE("the domain option replaces the configured domain only when it is a domain id", "[app]") {
  rt::DaemonConfig c;
  const int configured = c.dds.domain_id;
  rt::app::apply_domain(c, -1);
  CHECK(c.dds.domain_id == configured);
  rt::app::apply_domain(c, configured + 3);
  CHECK(c.dds.domain_id == configured + 3);
}
