// A source that assembles no frame says why: the packets it received, what
// the decoder refused and a guess from their size; a replay that ends
// without a frame exits non-zero.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <csignal>

#include <nlohmann/json.hpp>

#include "process.hpp"

using rt::test::Child;

namespace {
// Replays `pcap` with `metadata` and extra --set overrides; the daemon's
// whole log (stderr through a shell) and its exit status.
std::pair<std::string, int> replay(const std::string& pcap, const std::string& metadata, const std::string& extra,
                                   const std::string& log) {
  const std::string cmd = "exec '" + rt::test::binary("src/daemon/roadside-tracker") +
                          "' --set source.type=pcap --set source.pcap=" + pcap + " --set source.metadata=" + metadata +
                          " --set source.replay_speed=0 --set dds.domain_id=" + std::to_string(rt::test::unique_domain(31)) +
                          " " + extra + " 2>" + log;
  Child d({"/bin/sh", "-c", cmd}, rt::test::loopback_dds_env(), false);
  const int rc = d.wait_exit(std::chrono::seconds(60));
  std::ifstream in(log);
  return {std::string(std::istreambuf_iterator<char>(in), {}), rc};
}
}  // namespace

TEST_CASE("a replay that assembles no frame says why and exits 1", "[e2e][ingest]") {
  char dir[] = "/tmp/rt-noframe-XXXXXX";
  REQUIRE(mkdtemp(dir) != nullptr);
  const std::string out = dir;
  Child sim({rt::test::binary("tools/sim/roadside-sim"), rt::test::source("tests/scenarios/straight_road.yaml"), out,
             "--duration", "1"});
  REQUIRE(sim.wait_exit(std::chrono::seconds(60)) == 0);
  const std::string pcap = out + "/capture.pcap", metadata = out + "/metadata.json";

  SECTION("control: the capture as it is gives frames and exit 0") {
    const auto [log, rc] = replay(pcap, metadata, "", out + "/ok.log");
    CHECK(rc == 0);
    CHECK(log.find("without a frame") == std::string::npos);
  }
  SECTION("the wrong port: packets to other ports are counted and named") {
    const auto [log, rc] = replay(pcap, metadata, "--set source.port=1", out + "/port.log");
    INFO(log);
    CHECK(rc == 1);
    CHECK(log.find("the source ended without a frame: no packet to source.port 1") != std::string::npos);
    CHECK(log.find("to port 7502") != std::string::npos);
    CHECK(log.find("this looks like an Ouster") != std::string::npos);
  }
  SECTION("a packet format the metadata does not describe: the refusals, the size and the guess") {
    auto md = nlohmann::json::parse(std::ifstream(metadata));
    md["lidar_data_format"]["udp_profile_lidar"] = "LEGACY";
    md["config_params"]["udp_profile_lidar"] = "LEGACY";
    std::ofstream(out + "/legacy.json") << md.dump();
    const auto [log, rc] = replay(pcap, out + "/legacy.json", "", out + "/format.log");
    INFO(log);
    CHECK(rc == 1);
    CHECK(log.find("none assembled into a frame; refused: wrong_size") != std::string::npos);
    CHECK(log.find("-byte packets: this looks like an Ouster") != std::string::npos);
    CHECK(log.find("source.family is ouster") != std::string::npos);
  }
  std::filesystem::remove_all(out);
}

TEST_CASE("a live source with no frame in its first seconds says why, once, and keeps running", "[e2e][ingest]") {
  char dir[] = "/tmp/rt-noframe-live-XXXXXX";
  REQUIRE(mkdtemp(dir) != nullptr);
  const std::string log = std::string(dir) + "/daemon.log";
  Child sim({rt::test::binary("tools/sim/roadside-sim"), rt::test::source("tests/scenarios/straight_road.yaml"), dir,
             "--duration", "1"});
  REQUIRE(sim.wait_exit(std::chrono::seconds(60)) == 0);
  const std::string cmd = "exec '" + rt::test::binary("src/daemon/roadside-tracker") + "' --set source.metadata=" + dir +
                          "/metadata.json --set source.type=udp --set source.bind_address=127.0.0.1 --set source.port=" +
                          std::to_string(20000 + rt::test::unique_domain(32)) +
                          " --set dds.domain_id=" + std::to_string(rt::test::unique_domain(33)) + " 2>" + log;
  Child d({"/bin/sh", "-c", cmd}, rt::test::loopback_dds_env(), false);
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(log);
    text.assign(std::istreambuf_iterator<char>(in), {});
    if (text.find("no frame assembled in 5 s") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  INFO(text);
  CHECK(text.find("no frame assembled in 5 s: no packet received") != std::string::npos);
  d.signal(SIGTERM);
  CHECK(d.wait_exit(std::chrono::seconds(10)) == 0);  // stopped by the operator: not a failure
  std::filesystem::remove_all(dir);
}
