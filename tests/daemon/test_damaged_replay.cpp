// The daemon on a real capture cut off in the middle of a record: one warning
// names the byte offset of the first bad record, the end line repeats it, the
// frames before it are processed and the exit status is 0. The start log's
// view line names the sensor's calibration, and a configured elevation that
// does not fit it is warned of.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "process.hpp"
#include "test_support.hpp"

using rt::test::Child;

namespace {
std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("a truncated capture: the daemon names the first bad record's byte offset, processes the frames before it, exits 0",
          "[e2e][ingest][data]") {
  const auto dir = rt::test::shared_data() / "nebula/velodyne_vlp16";
  RT_REQUIRE_DATA(dir);
  std::ifstream in(dir / "DERIVED_velodyne_vlp16_from_bag.pcap", std::ios::binary);
  const std::string whole{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  // The records (24-byte file header, 16-byte record headers with caplen at +8).
  std::vector<std::size_t> records;
  for (std::size_t at = 24; at + 16 <= whole.size();) {
    std::uint32_t caplen = 0;
    std::memcpy(&caplen, whole.data() + at + 8, 4);
    records.push_back(at);
    at += 16 + caplen;
  }
  REQUIRE(records.size() > 500);
  const std::size_t bad = records[records.size() * 2 / 3];
  char tmp[] = "/tmp/rt-damaged-XXXXXX";
  REQUIRE(mkdtemp(tmp) != nullptr);
  const std::string pcap = std::string(tmp) + "/cut.pcap", log = std::string(tmp) + "/daemon.log";
  std::ofstream(pcap, std::ios::binary).write(whole.data(), static_cast<std::streamsize>(bad + 16 + 200));

  const std::string cmd = "exec '" + rt::test::binary("src/daemon/roadside-tracker") +
                          "' --set source.type=pcap --set source.family=velodyne --set source.velodyne_model=VLP16"
                          " --set source.port=2368 --set source.pcap=" +
                          pcap + " --set source.metadata=" + (dir / "VLP16.yaml").string() +
                          " --set source.replay_speed=0 --set pipeline.shedding=none --set preprocess.max_elevation_deg=45"
                          " --set dds.domain_id=" +
                          std::to_string(rt::test::unique_domain(41)) + " 2>" + log;
  Child d({"/bin/sh", "-c", cmd}, rt::test::loopback_dds_env(), false);
  const int rc = d.wait_exit(std::chrono::seconds(60));
  std::ifstream l(log);
  const std::string text{std::istreambuf_iterator<char>(l), std::istreambuf_iterator<char>()};
  INFO(text);
  CHECK(rc == 0);
  const std::string where = "damaged at byte " + std::to_string(bad) + " (record ";
  CHECK(count_of(text, where) == 2);  // the warning when it is met, and the end line
  CHECK(count_of(text, "every frame before it is processed") == 1);
  std::smatch m;
  REQUIRE(std::regex_search(
      text, m, std::regex("stopped after ([0-9]+) frames \\([0-9]+ deadline misses\\); the capture is damaged at byte ([0-9]+)")));
  CHECK(std::stoul(m[1].str()) >= 2);  // the revolutions before the cut
  CHECK(m[2].str() == std::to_string(bad));
  // The view from the calibration; the configured top of the view 45 deg does not fit a VLP-16's 15.
  CHECK(count_of(text, "preprocess.min_elevation_deg -15 from metadata (Velodyne calibration VLP16.yaml vert_correction)") == 1);
  CHECK(count_of(text, "view: preprocess.max_elevation_deg 45 disagrees with the sensor's 15") == 1);
  std::filesystem::remove_all(tmp);
}
