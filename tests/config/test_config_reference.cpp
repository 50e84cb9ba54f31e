#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/config_loader.hpp"
#include "process.hpp"

TEST_CASE("docs/configuration.md's reference is the one the schema generates", "[config][docs]") {
  std::ifstream in(rt::test::source("docs/configuration.md"));
  REQUIRE(in);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string readme = buf.str();
  const std::string begin = "<!-- config-reference:begin -->\n", end = "<!-- config-reference:end -->";
  const auto i = readme.find(begin), j = readme.find(end);
  REQUIRE(i != std::string::npos);
  REQUIRE(j != std::string::npos);
  INFO("run tools/update-config-reference.sh after changing a config struct");
  CHECK(readme.substr(i + begin.size(), j - i - begin.size()) == rt::config_reference_markdown());
}

TEST_CASE("every commented example config in config/ is valid", "[config][docs]") {
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(rt::test::source("config"))) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path().string());
    CHECK_NOTHROW(rt::load_config(e.path().string()));
    ++checked;
  }
  CHECK(checked >= 1);
}
