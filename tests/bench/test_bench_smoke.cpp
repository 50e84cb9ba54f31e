// roadside-bench runs a short pass and writes well-formed JSON with every
// figure the issue asks for. Nothing here depends on how fast the machine is.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "process.hpp"

namespace {

nlohmann::json run_bench(const std::string& args) {
  const std::string out = "/tmp/roadside-bench-smoke-" + std::to_string(getpid()) + ".json";
  std::remove(out.c_str());
  const std::string cmd = rt::test::program_command(RT_BENCH_EXE) + " " + args + " --json " + out + " --domain " +
                          std::to_string(rt::test::unique_domain(15)) + " >/dev/null 2>&1";  // a domain of its own
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream f(out);
  REQUIRE(f.good());
  nlohmann::json j = nlohmann::json::parse(f);  // throws (fails the test) on malformed JSON
  std::remove(out.c_str());
  return j;
}

void check_summary(const nlohmann::json& s) {
  for (const char* k : {"p50", "p95", "p99", "p99_9", "max"}) {
    REQUIRE(s.contains(k));
    REQUIRE(s[k].is_number());
  }
  // Measured: the slowest frame took some time (0 would be a figure never filled in).
  CHECK(s["max"].get<double>() > 0.0);
  CHECK(s["p50"].get<double>() >= 0.0);
  CHECK(s["p50"].get<double>() <= s["p95"].get<double>());
  CHECK(s["p95"].get<double>() <= s["p99"].get<double>());
  CHECK(s["p99"].get<double>() <= s["p99_9"].get<double>());
  CHECK(s["p99_9"].get<double>() <= s["max"].get<double>());
}

}  // namespace

TEST_CASE("roadside-bench --frames 20 writes valid JSON with every figure", "[bench]") {
  const nlohmann::json j = run_bench("--frames 20 --warmup 5 --repeat 1 --distinct 8 --pcl-frames 2 --scenario S1");
  REQUIRE(j["frames"].get<int>() == 20);
  REQUIRE(j["scenarios"].size() == 1);
  const nlohmann::json& s = j["scenarios"][0];
  CHECK(s["name"] == "S1");
  // The scenario really produced points and objects through the decoder and the stages.
  CHECK(s["points_in"].get<double>() > 10000.0);
  CHECK(s["packets_refused"].get<int>() == 0);
  CHECK(s["tracks"].get<double>() > 0.0);
  check_summary(s["end_to_end_ms"]);
  for (const char* stage : {"preprocess", "track", "georef", "publish"}) {
    REQUIRE(s["stages_ms"].contains(stage));
    check_summary(s["stages_ms"][stage]);
    CHECK(s["stages_ms"][stage]["allocs_per_frame"].is_number());  // present (its value is no requirement here)
  }
  // End to end covers the stages run in turn.
  CHECK(s["end_to_end_ms"]["max"].get<double>() >= s["stages_ms"]["track"]["p50"].get<double>());
  CHECK(s["fps"].get<double>() > 0.0);
  CHECK(s["rss_peak_mb"].get<double>() > 0.0);
  CHECK(s["allocs_per_frame"].is_number());
  // The PCL chain ran on the same frames and found the same clusters.
  const nlohmann::json& a = s["pcl"]["agreement"];
  CHECK(a["pcl_clusters"].get<int>() > 0);
  CHECK(a["matched"].get<int>() == a["pcl_clusters"].get<int>());
  CHECK(s["pcl"]["ratio"].get<double>() > 0.0);
}

TEST_CASE("roadside-bench refuses an unknown scenario", "[bench]") {
  const std::string cmd = std::string(RT_BENCH_EXE) + " --frames 1 --scenario S99 >/dev/null 2>&1";
  CHECK(std::system(cmd.c_str()) != 0);
}
