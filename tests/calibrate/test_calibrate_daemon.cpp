// mounting.auto and the drift report in the daemon, on a roadside-sim capture
// replayed with a wrong mounting in the config: with auto the daemon levels
// itself (the log names the fitted mounting, within 0.05 m and 0.1 deg of the
// scene's) and reports no drift; without it, the drift check reports the
// wrong pitch.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "process.hpp"

using rt::test::Child;

namespace {

std::string run_daemon(const std::string& dir, bool auto_level, int salt) {
  const std::string cmd = rt::test::binary("src/daemon/roadside-tracker") + " --set source.type=pcap --set source.pcap=" + dir +
                          "/capture.pcap --set source.metadata=" + dir +
                          "/metadata.json --set source.replay_speed=0 --set pipeline.shedding=none"
                          " --set mounting.height=5.0 --set mounting.pitch_deg=15 --set mounting.roll_deg=180"
                          " --set mounting.auto=" +
                          (auto_level ? "true" : "false") +
                          " --set mounting.auto_seconds=2 --set mounting.drift_check_s=0.2"
                          " --set dds.domain_id=" +
                          std::to_string(rt::test::unique_domain(salt)) + " 2>&1";
  Child d({"/bin/sh", "-c", cmd}, rt::test::loopback_dds_env());
  std::string line, all;
  while (d.read_line(line, std::chrono::seconds(60))) all += line + "\n";
  CHECK(d.wait_exit(std::chrono::seconds(60)) == 0);
  return all;
}

}  // namespace

TEST_CASE("calibrate daemon: mounting.auto levels a wrong mounting, the drift check reports it otherwise",
          "[calibrate][daemon]") {
  std::string dir = "/tmp/rt-calibrate-daemon-XXXXXX";
  REQUIRE(mkdtemp(dir.data()) != nullptr);
  // straight_road: height 5.9, pitch 20, roll 180, yaw 0.
  Child sim({rt::test::binary("tools/sim/roadside-sim"), rt::test::source("tests/scenarios/straight_road.yaml"), dir,
             "--duration", "4"});
  REQUIRE(sim.wait_exit(std::chrono::seconds(60)) == 0);

  const std::string with = run_daemon(dir, true, 31);
  INFO(with);
  std::smatch m;
  REQUIRE(std::regex_search(with, m,
                            std::regex(R"(mounting\.auto: height ([-0-9.]+) m, roll ([-0-9.]+) deg, pitch ([-0-9.]+) deg)")));
  CHECK(std::abs(std::stod(m[1]) - 5.9) <= 0.05);
  CHECK(std::abs(std::abs(std::stod(m[2])) - 180.0) <= 0.1);
  CHECK(std::abs(std::stod(m[3]) - 20.0) <= 0.1);
  CHECK(with.find("mounting drifted") == std::string::npos);

  const std::string without = run_daemon(dir, false, 32);
  INFO(without);
  CHECK(without.find("mounting.auto") == std::string::npos);
  REQUIRE(std::regex_search(without, m, std::regex(R"(mounting drifted: the ground is tilted ([0-9.]+) deg and ([-+0-9.]+) m)")));
  CHECK(std::abs(std::stod(m[1]) - 5.0) <= 0.2);   // pitch 15 configured, 20 true
  CHECK(std::abs(std::stod(m[2]) - 0.9) <= 0.05);  // 5.0 m configured, 5.9 true
  std::filesystem::remove_all(dir);
}
