// The embedded simulated stream: Ouster packets of the built-in scenario,
// paced at the sensor's column times in real time.
#include <catch2/catch.hpp>
#include <ctime>
#include <nlohmann/json.hpp>

#include "sim/simulated_stream.hpp"

namespace {
std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
std::int64_t first_column_ts(const rt::Packet& p) {
  std::int64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::int64_t>(p.data[32 + i]) << (8 * i);
  return v;
}
}  // namespace

TEST_CASE("simulated stream: built-in default, metadata and packets", "[sim][stream]") {
  auto s = rt::make_simulated_stream("", false, false);
  const auto meta = nlohmann::json::parse(s.metadata_json);
  CHECK(meta.at("lidar_data_format").at("udp_profile_lidar") == "RNG19_RFL8_SIG16_NIR16");
  CHECK(meta.at("lidar_data_format").at("column_window")[0] == 208);
  rt::Packet p;
  int n = 0;
  std::int64_t last_ts = 0;
  while (n < 100 && s.packets->next(p, std::chrono::milliseconds(100)) == rt::PacketStatus::kPacket) {
    CHECK(p.size == 24832U);
    CHECK(p.dst_port == 7502);
    CHECK(p.data[0] == 1);
    const auto ts = first_column_ts(p);
    CHECK(ts > last_ts);
    last_ts = ts;
    ++n;
  }
  CHECK(n == 100);
  CHECK_THROWS_WITH(rt::make_simulated_stream("/nonexistent.yaml", false, false), Catch::Contains("/nonexistent.yaml"));
}

TEST_CASE("simulated stream: real time releases packets after their column times", "[sim][stream]") {
  auto s = rt::make_simulated_stream("", true, true);
  rt::Packet p;
  int got = 0, early = 0;
  const auto t0 = now_ns();
  const auto deadline = t0 + 20'000'000'000LL;  // a deadline for the loop, not a timing check
  while (got < 20 && now_ns() < deadline) {
    const auto st = s.packets->next(p, std::chrono::milliseconds(200));
    if (st != rt::PacketStatus::kPacket) continue;
    ++got;
    // A packet is released when its last column is measured: never before its first.
    if (p.host_time_ns < first_column_ts(p)) ++early;
  }
  REQUIRE(got == 20);
  CHECK(early == 0);
  const double elapsed_ms = static_cast<double>(now_ns() - t0) * 1e-6;
  // 20 packets of one frame span most of the 120 deg window (a third of 100 ms):
  // released in real time they cannot come sooner (a load only delays them, so
  // there is no upper bound: the 20 s deadline above ends a stream that stalls).
  CHECK(elapsed_ms > 25.0);
}

TEST_CASE("simulated stream: a scenario file ends, or loops with time running on", "[sim][stream]") {
  const std::string path = std::string(RT_SOURCE_DIR) + "/tests/scenarios/straight_road.yaml";  // 10 s = 100 frames
  const std::size_t per_frame = 416 / 16 - 208 / 16 + 1;                                        // e1r window packets
  {
    auto s = rt::make_simulated_stream(path, false, false);
    rt::Packet p;
    std::size_t n = 0;
    while (s.packets->next(p, std::chrono::milliseconds(10)) == rt::PacketStatus::kPacket) ++n;
    CHECK(n == 100 * per_frame);
    CHECK(s.packets->next(p, std::chrono::milliseconds(10)) == rt::PacketStatus::kEnd);
  }
  {
    auto s = rt::make_simulated_stream(path, false, true);
    rt::Packet p;
    std::int64_t last = 0;
    bool monotonic = true;
    for (std::size_t n = 0; n < 130 * per_frame; ++n) {
      REQUIRE(s.packets->next(p, std::chrono::milliseconds(10)) == rt::PacketStatus::kPacket);
      const auto ts = first_column_ts(p);
      monotonic = monotonic && ts > last;
      last = ts;
    }
    CHECK(monotonic);  // sensor time keeps running across the loop
  }
}
