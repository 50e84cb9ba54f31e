// The daemon in one process, a subscriber (roadside-echo) in another, over
// real Cyclone DDS on loopback.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <set>

#include "process.hpp"

using nlohmann::json;
using rt::test::Child;

TEST_CASE("object lists and diagnostics reach a subscriber in another process", "[e2e][dds]") {
  const int domain = rt::test::unique_domain(1);
  const auto env = rt::test::loopback_dds_env();
  Child daemon({rt::test::binary("src/daemon/roadside-tracker"), "--set", "dds.domain_id=" + std::to_string(domain), "--set",
                "node.id=e2e-node"},
               env, false);
  Child echo({rt::test::binary("tools/echo/roadside-echo"), "--json", "--diagnostics", "--domain", std::to_string(domain), "-n",
              "30", "--timeout", "40"},
             env);

  std::vector<json> lists, diagnostics;
  std::string line;
  while (lists.size() < 30 && echo.read_line(line, std::chrono::seconds(20))) {
    const json j = json::parse(line);
    (j.contains("diagnostics") ? diagnostics : lists).push_back(j);
  }
  REQUIRE(lists.size() == 30);
  int gaps = 0;
  for (std::size_t i = 0; i < lists.size(); ++i) {
    const auto& j = lists[i];
    CHECK(j["sensor_id"] == "e2e-node");
    CHECK(j["latency_ms"].get<double>() > 0.0);
    // A sanity bound, not the deadline: timing is measured by the benchmarks,
    // not asserted on a shared machine.
    CHECK(j["latency_ms"].get<double>() < 1000.0);
    CHECK(j["objects"].is_array());
    if (i > 0) {
      const auto seq = j["frame"].get<long long>(), prev = lists[i - 1]["frame"].get<long long>();
      CHECK(seq > prev);
      gaps += static_cast<int>(seq - prev - 1);
      const double dt = j["stamp"].get<double>() - lists[i - 1]["stamp"].get<double>();
      CHECK(dt == Approx(0.1 * static_cast<double>(seq - prev)).margin(0.03));  // the sensor's 10 Hz
    }
  }
  REQUIRE_FALSE(diagnostics.empty());
  const auto& d = diagnostics.back()["diagnostics"];
  // Reliable delivery: a live subscriber sees every frame the daemon did not
  // shed to stay on time (a slow sanitizer build sheds some), one aside.
  const auto shed = d["frames_shed"].get<long long>();
  INFO("frames shed by the daemon: " << shed);
  CHECK(gaps <= 1 + shed);
  CHECK(d["sensor_id"] == "e2e-node");
  CHECK(d["frames_processed"].get<long long>() > 0);
  CHECK(d["version"].get<std::string>().size() > 0);
  CHECK(d["config_hash"].get<std::string>().size() == 16);
  CHECK(d["rss_bytes"].get<long long>() > 0);
  // Every named case of the measurement model is counted (docs/observer.md).
  REQUIRE(d.contains("measurement_cases"));
  CHECK(d["measurement_cases"].contains("person_group"));
  CHECK(d["measurement_cases"]["person_group"].get<long long>() >= 0);
  CHECK(d["lanes"]["state"] == "off");  // tracking.learned_lanes is off by default
  CHECK(d["measurement_cases"].contains("background_held"));
  CHECK(d["measurement_cases"].contains("class_length"));

  daemon.signal(SIGTERM);
  CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
}

TEST_CASE("with default settings only object lists and diagnostics are published", "[e2e][dds][privacy]") {
  const int domain = rt::test::unique_domain(2);
  const auto env = rt::test::loopback_dds_env();
  const std::string dom = std::to_string(domain);
  {
    Child daemon({rt::test::binary("src/daemon/roadside-tracker"), "--set", "dds.domain_id=" + dom}, env, false);
    Child list({rt::test::binary("tools/echo/roadside-echo"), "--domain", dom, "--list-topics", "3"}, env);
    std::set<std::string> topics;
    std::string line;
    while (list.read_line(line, std::chrono::seconds(10))) topics.insert(line);
    CHECK(topics ==
          std::set<std::string>{"roadside_diagnostics (roadside::Diagnostics)", "roadside_objects (roadside::ObjectList)"});
    daemon.signal(SIGTERM);
    CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
  }
  {
    // The debug switch, clearly named, does publish raw points.
    Child daemon(
        {rt::test::binary("src/daemon/roadside-tracker"), "--set", "dds.domain_id=" + dom, "--set", "dds.publish_points=true"},
        env, false);
    Child echo(
        {rt::test::binary("tools/echo/roadside-echo"), "--json", "--points", "--domain", dom, "-n", "10", "--timeout", "20"}, env);
    int clouds = 0;
    std::string line;
    while (echo.read_line(line, std::chrono::seconds(20)))
      if (line.find("\"debug_points\"") != std::string::npos) ++clouds;
    CHECK(clouds > 0);
    daemon.signal(SIGTERM);
    CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
  }
}

TEST_CASE("a bad configuration stops the start with the file, key and expectation", "[e2e][config]") {
  // Asserted: exit code 2 and one message naming the file, the line, the key
  // path and what was expected.
  char path[] = "/tmp/rt-badconfig-XXXXXX";
  const int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  close(fd);
  std::ofstream(path) << "preprocess:\n  voxel_leaf: -3\n";
  Child bad({rt::test::binary("src/daemon/roadside-tracker"), "--check-config", "--config", path}, {}, true, true);
  std::string message;
  CHECK(bad.wait_for_line("preprocess.voxel_leaf", std::chrono::seconds(10), &message));
  INFO(message);
  CHECK_THAT(message, Catch::Contains(std::filesystem::path(path).filename().string() + ":2:") &&
                          Catch::Contains("expected a number in [0.01, 2]") && Catch::Contains("got '-3'"));
  CHECK(bad.wait_exit(std::chrono::seconds(10)) == 2);
  unlink(path);
  Child good({rt::test::binary("src/daemon/roadside-tracker"), "--check-config"});
  std::string line;
  REQUIRE(good.read_line(line, std::chrono::seconds(10)));
  CHECK(line.find("configuration is valid") != std::string::npos);
  CHECK(good.wait_exit(std::chrono::seconds(10)) == 0);
}

TEST_CASE("traffic statistics reach a subscriber in another process, and a late joiner at once", "[e2e][dds][traffic]") {
  const int domain = rt::test::unique_domain(5);
  const std::string dom = std::to_string(domain);
  const auto env = rt::test::loopback_dds_env();
  // The built-in intersection, one zone over all of it and one line: 5 s intervals.
  Child daemon({rt::test::binary("src/daemon/roadside-tracker"), "--set", "dds.domain_id=" + dom, "--set", "node.id=traffic-node",
                "--set", "traffic.intervals_s=[5]", "--set",
                "traffic.zones=[{name: all, kind: carriageway, vertices: [[-80, -80], [80, -80], [80, 80], [-80, 80]]}]", "--set",
                "traffic.lines=[{name: x0, from: [0, -80], to: [0, 80], heading_deg: 0}]"},
               env, false);
  Child echo({rt::test::binary("tools/echo/roadside-echo"), "--json", "--traffic", "--domain", dom, "--timeout", "40"}, env);
  std::vector<json> stats;
  std::string line;
  while (stats.size() < 4 && echo.read_line(line, std::chrono::seconds(20))) {
    const json j = json::parse(line);
    if (j.contains("zone_stats")) stats.push_back(j["zone_stats"]);
  }
  REQUIRE(stats.size() == 4);  // two intervals of the zone and the line
  std::set<std::string> zones;
  for (const auto& s : stats) {
    CHECK(s["sensor_id"] == "traffic-node");
    CHECK(s["interval_s"].get<double>() == 5.0);
    CHECK(s["end"].get<double>() - s["start"].get<double>() == Approx(5.0));
    CHECK(s["kind"] == (s["zone"] == "x0" ? "line" : "zone"));
    CHECK(s["frames"].get<int>() > 0);
    CHECK(s["classes"].contains("car"));
    zones.insert(s["zone"].get<std::string>());
  }
  CHECK(zones == std::set<std::string>{"all", "x0"});
  CHECK(stats.back()["end"].get<double>() > stats.front()["end"].get<double>());  // the second interval
  // The second interval is whole: the scene's road users were in the zone.
  for (const auto& s : stats)
    if (s["zone"] == "all" && s["end"] == stats.back()["end"]) CHECK(s["occupancy"].get<double>() > 0.0);

  // A late joiner, right after an interval closed (the next one closes in
  // 5 s), gets each zone's statistics of that interval: the history, at once.
  const double last_end = stats.back()["end"].get<double>();
  Child late({rt::test::binary("tools/echo/roadside-echo"), "--json", "--traffic", "--domain", dom, "--timeout", "20"}, env);
  std::set<std::string> late_zones;
  while (late_zones.size() < 2 && late.read_line(line, std::chrono::seconds(4))) {
    const json j = json::parse(line);
    if (!j.contains("zone_stats")) continue;
    CHECK(j["zone_stats"]["end"].get<double>() == last_end);
    late_zones.insert(j["zone_stats"]["zone"].get<std::string>());
  }
  CHECK(late_zones == std::set<std::string>{"all", "x0"});
  daemon.signal(SIGTERM);
  CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
}

TEST_CASE("a traffic zone that is no polygon stops the start", "[e2e][config][traffic]") {
  Child bad({rt::test::binary("src/daemon/roadside-tracker"), "--check-config", "--set",
             "traffic.zones=[{name: a, vertices: [[0, 0], [1, 1]]}]"});
  CHECK(bad.wait_exit(std::chrono::seconds(10)) == 2);
  Child good({rt::test::binary("src/daemon/roadside-tracker"), "--check-config", "--set",
              "traffic.zones=[{name: a, vertices: [[0, 0], [1, 1], [0, 1]]}]"});
  std::string line;
  REQUIRE(good.read_line(line, std::chrono::seconds(10)));
  CHECK(line.find("configuration is valid") != std::string::npos);
  CHECK(good.wait_exit(std::chrono::seconds(10)) == 0);
}
