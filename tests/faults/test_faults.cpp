// Faults the daemon must survive, each asserted from outside, as a traffic
// centre sees it: through roadside-echo in another process over DDS.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "process.hpp"

using nlohmann::json;
using rt::test::Child;

namespace {

struct Observed {
  std::vector<json> lists;
  std::vector<json> diagnostics;
};

// Reads echo's JSON lines until `lists` object lists have arrived (or the time is up).
Observed observe(Child& echo, std::size_t lists, std::chrono::seconds timeout) {
  Observed o;
  std::string line;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (o.lists.size() < lists && std::chrono::steady_clock::now() < end && echo.read_line(line, std::chrono::seconds(5))) {
    const json j = json::parse(line);
    if (j.contains("diagnostics")) o.diagnostics.push_back(j["diagnostics"]);
    else o.lists.push_back(j);
  }
  return o;
}

}  // namespace

TEST_CASE("a full disk stops the recording with an error in the diagnostics, tracking goes on", "[faults]") {
  // What is asserted: with output.jsonl on a device that is always full, the
  // daemon keeps publishing object lists, and its diagnostics name the error.
  const std::string dom = std::to_string(rt::test::unique_domain(11));
  const auto env = rt::test::loopback_dds_env();
  Child daemon({rt::test::binary("src/daemon/roadside-tracker"), "--set", "dds.domain_id=" + dom, "--set",
                "output.jsonl=/dev/full", "--set", "dds.diagnostics_period_s=0.3"},
               env, false);
  Child echo({rt::test::binary("tools/echo/roadside-echo"), "--json", "--diagnostics", "--domain", dom}, env);
  const auto o = observe(echo, 20, std::chrono::seconds(30));
  CHECK(o.lists.size() == 20);
  bool error_reported = false;
  for (const auto& d : o.diagnostics)
    if (d["recording_error"].get<std::string>().find("No space left on device") != std::string::npos) error_reported = true;
  CHECK(error_reported);
  daemon.signal(SIGTERM);
  CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
}

TEST_CASE("SIGHUP with an invalid file keeps the old configuration in force", "[faults]") {
  // What is asserted: the config hash in the diagnostics is unchanged after a
  // reload of an invalid file, and changes after a reload of a valid one.
  char path[] = "/tmp/rt-faults-XXXXXX";
  const int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  close(fd);
  const std::string dom = std::to_string(rt::test::unique_domain(12));
  const auto write_file = [&](const std::string& text) { std::ofstream(path) << text; };
  write_file("dds: {domain_id: " + dom + ", diagnostics_period_s: 0.2}\npreprocess: {voxel_leaf: 0.1}\n");
  const auto env = rt::test::loopback_dds_env();
  // The daemon's log (stderr) is read: it acknowledges each reload.
  Child daemon({rt::test::binary("src/daemon/roadside-tracker"), "--config", path}, env, false, true);
  Child echo({rt::test::binary("tools/echo/roadside-echo"), "--json", "--diagnostics", "--domain", dom}, env);
  const auto hash_now = [&] {
    const auto o = observe(echo, 6, std::chrono::seconds(20));
    REQUIRE_FALSE(o.diagnostics.empty());
    return o.diagnostics.back()["config_hash"].get<std::string>();
  };
  const std::string before = hash_now();

  write_file("preprocess: {voxel_leaf: -1}\n");
  daemon.signal(SIGHUP);
  // The refusal is acknowledged before the hash is compared: "unchanged" is
  // then the reload's outcome, not a reload that has not happened yet.
  REQUIRE(daemon.wait_for_line("reload refused, keeping the running configuration", std::chrono::seconds(20)));
  // The message's next line names the key.
  CHECK(daemon.wait_for_line("preprocess.voxel_leaf", std::chrono::seconds(5)));
  CHECK(hash_now() == before);

  write_file("dds: {domain_id: " + dom + ", diagnostics_period_s: 0.2}\npreprocess: {voxel_leaf: 0.2}\n");
  daemon.signal(SIGHUP);
  CHECK(daemon.wait_for_line("reloaded ", std::chrono::seconds(20)));
  // The new hash shows once the reload is through: under a sanitizer on a
  // loaded machine that takes longer than any fixed sleep, so read on until
  // it shows (or 15 s pass).
  const auto changed = [&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
    while (std::chrono::steady_clock::now() < until) {
      if (hash_now() != before) return true;
    }
    return false;
  };
  CHECK(changed());

  daemon.signal(SIGTERM);
  CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
  unlink(path);
}

TEST_CASE("a subscriber that comes and goes, and one that is stuck, do not disturb the publisher", "[faults][dds]") {
  // What is asserted: three subscribers in turn each receive increasing lists,
  // and the publish stage never blocks: its p99 stays far below one frame
  // period (a generous bound on a shared machine; the DDS writer keeps the
  // last sample only and so never waits for a reader).
  const std::string dom = std::to_string(rt::test::unique_domain(13));
  const auto env = rt::test::loopback_dds_env();
  Child daemon(
      {rt::test::binary("src/daemon/roadside-tracker"), "--set", "dds.domain_id=" + dom, "--set", "dds.diagnostics_period_s=0.3"},
      env, false);
  // A slow subscriber: a reader process that is stopped (SIGSTOP) and takes
  // nothing, for the whole test, next to the ones that come and go.
  // It is stopped once it has matched and received a list, so the publisher
  // does have a reader that takes nothing.
  Child slow({rt::test::binary("tools/echo/roadside-echo"), "--json", "--domain", dom}, env);
  std::string first;
  REQUIRE(slow.read_line(first, std::chrono::seconds(20)));
  CHECK(json::parse(first).contains("frame"));
  slow.signal(SIGSTOP);
  for (int round = 0; round < 3; ++round) {
    Child echo({rt::test::binary("tools/echo/roadside-echo"), "--json", "--diagnostics", "--domain", dom}, env);
    const auto o = observe(echo, 10, std::chrono::seconds(20));
    REQUIRE(o.lists.size() == 10);
    for (std::size_t i = 1; i < o.lists.size(); ++i)
      CHECK(o.lists[i]["frame"].get<long long>() > o.lists[i - 1]["frame"].get<long long>());
    REQUIRE_FALSE(o.diagnostics.empty());  // the p99 check below checks something
    for (const auto& d : o.diagnostics) CHECK(d["stages"]["publish"]["p99_ms"].get<double>() < 50.0);
  }
  slow.signal(SIGCONT);
  daemon.signal(SIGTERM);
  CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
}

TEST_CASE("a truncated capture ends cleanly, a corrupted one stops with a clear error", "[faults][pcap]") {
  // Asserted: a capture cut in the middle of a record is replayed up to the
  // cut and the daemon ends with exit 0; a capture whose file header is
  // garbage stops the start with exit 1 and a message naming the file.
  char dir[] = "/tmp/rt-capture-XXXXXX";
  REQUIRE(mkdtemp(dir) != nullptr);
  const std::string out = dir;
  Child sim({rt::test::binary("tools/sim/roadside-sim"), rt::test::source("tests/scenarios/straight_road.yaml"), out,
             "--duration", "2"});
  REQUIRE(sim.wait_exit(std::chrono::seconds(60)) == 0);
  const auto size = std::filesystem::file_size(out + "/capture.pcap");
  std::filesystem::copy_file(out + "/capture.pcap", out + "/cut.pcap");
  std::filesystem::resize_file(out + "/cut.pcap", size * 6 / 10 + 7);  // mid-record
  std::filesystem::copy_file(out + "/capture.pcap", out + "/bad.pcap");
  {
    std::fstream f(out + "/bad.pcap", std::ios::in | std::ios::out | std::ios::binary);
    f.write("this is not a pcap header", 24);
  }
  const auto replay = [&](const std::string& pcap, const std::string& record, bool read_log = false) {
    return std::make_unique<Child>(
        std::vector<std::string>{rt::test::binary("src/daemon/roadside-tracker"), "--set", "source.type=pcap", "--set",
                                 "source.pcap=" + pcap, "--set", "source.metadata=" + out + "/metadata.json", "--set",
                                 "source.replay_speed=0", "--set", "pipeline.shedding=none", "--set", "output.jsonl=" + record,
                                 "--set", "dds.domain_id=" + std::to_string(rt::test::unique_domain(14))},
        rt::test::loopback_dds_env(), false, read_log);
  };
  auto cut = replay(out + "/cut.pcap", out + "/cut.jsonl");
  CHECK(cut->wait_exit(std::chrono::seconds(60)) == 0);
  std::ifstream rec(out + "/cut.jsonl");
  int lines = 0;
  for (std::string l; std::getline(rec, l);) ++lines;
  CHECK(lines >= 8);  // 20 frames in the capture, about 60 % of them kept
  CHECK(lines <= 14);

  auto bad = replay(out + "/bad.pcap", out + "/bad.jsonl", true);
  std::string message;
  CHECK(bad->wait_for_line("bad.pcap", std::chrono::seconds(30), &message));  // the message names the file
  INFO(message);
  CHECK(bad->wait_exit(std::chrono::seconds(30)) == 1);
  std::filesystem::remove_all(out);
}
