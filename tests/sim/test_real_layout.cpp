// The packet layout we write, checked against real Ouster captures (shared
// data, read in place): the same header offsets hold the real sensor's
// packet type, frame id, init id and serial, and the column headers hold
// consecutive measurement ids, valid status and timestamps one column apart.
#include <pcap/pcap.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "reference_decoder.hpp"
#include "test_support.hpp"

namespace {
struct Capture {
  std::vector<std::vector<std::uint8_t>> payloads;  // UDP payloads to port 7502
};
Capture read_lidar_packets(const std::string& path) {
  Capture c;
  char err[PCAP_ERRBUF_SIZE];
  pcap_t* p = pcap_open_offline(path.c_str(), err);
  if (p == nullptr) return c;
  pcap_pkthdr* h = nullptr;
  const u_char* d = nullptr;
  while (pcap_next_ex(p, &h, &d) == 1) {
    if (h->caplen < 42 || d[23] != 17) continue;
    const std::size_t ihl = (d[14] & 0x0FU) * 4U;
    const std::size_t udp = 14 + ihl;
    if ((d[udp + 2] << 8 | d[udp + 3]) != 7502) continue;
    c.payloads.emplace_back(d + udp + 8, d + h->caplen);
  }
  pcap_close(p);
  return c;
}
}  // namespace

TEST_CASE("real OS-2-128 RNG19_RFL8_SIG16_NIR16 capture has the layout we write", "[sim][packets][data]") {
  const auto dir = rt::test::shared_data() / "ouster-sdk";
  RT_REQUIRE_DATA(dir / "OS-2-128-U1_v2.3.0_1024x10.pcap");
  std::ifstream mf(dir / "OS-2-128-U1_v2.3.0_1024x10.json");
  const auto meta = nlohmann::json::parse(mf);
  const auto cap = read_lidar_packets((dir / "OS-2-128-U1_v2.3.0_1024x10.pcap").string());
  REQUIRE(cap.payloads.size() == 64);
  const std::size_t px = 128;
  const std::size_t col = 12 + 12 * px;
  int expect_mid = -1;
  std::int64_t prev_ts = 0, first_ts = 0;
  int returns = 0;
  for (const auto& pk : cap.payloads) {
    REQUIRE(pk.size() == 32 + 16 * col + 32);
    CHECK(rt::test::rd(pk.data(), 2) == 0x1);
    CHECK(rt::test::rd(pk.data() + 2, 2) == 1259);
    CHECK(rt::test::rd(pk.data() + 4, 3) == meta.at("initialization_id").get<std::uint64_t>());
    CHECK(std::to_string(rt::test::rd(pk.data() + 7, 5)) == meta.at("prod_sn").get<std::string>());
    for (std::size_t k = 0; k < 16; ++k) {
      const std::uint8_t* c = pk.data() + 32 + k * col;
      const auto ts = static_cast<std::int64_t>(rt::test::rd(c, 8));
      const int mid = static_cast<int>(rt::test::rd(c + 8, 2));
      if (expect_mid >= 0) {
        CHECK(mid == expect_mid);
        // 1024 columns in 100 ms: 97.66 us apart (the sensor's stamps jitter by a few us).
        CHECK(std::abs(static_cast<double>(ts - prev_ts) - 97656.25) < 10000.0);
      }
      CHECK((c[10] & 1U) == 1U);
      if (mid == 0) first_ts = ts;
      expect_mid = mid + 1;
      prev_ts = ts;
      for (std::size_t b = 0; b < px; ++b) returns += (rt::test::rd(c + 12 + 12 * b, 4) & 0x7FFFFU) != 0 ? 1 : 0;
    }
  }
  CHECK(expect_mid == 1024);
  CHECK(static_cast<double>(prev_ts - first_ts) == Approx(1023 * 97656.25).epsilon(0.005));
  CHECK(returns > 100000);  // SOURCE.txt: 120k returns
}

TEST_CASE("real OS-1-32-G LEGACY capture has the layout we write", "[sim][packets][data]") {
  const auto dir = rt::test::shared_data() / "ouster-sdk";
  RT_REQUIRE_DATA(dir / "OS-1-32-G_v2.1.1_1024x10.pcap");
  const auto cap = read_lidar_packets((dir / "OS-1-32-G_v2.1.1_1024x10.pcap").string());
  REQUIRE(cap.payloads.size() == 64);
  const std::size_t px = 32, col = 16 + 12 * px + 4;
  int n = 0;
  for (const auto& pk : cap.payloads) {
    REQUIRE(pk.size() == 16 * col);
    for (std::size_t k = 0; k < 16; ++k) {
      const std::uint8_t* c = pk.data() + k * col;
      const auto mid = rt::test::rd(c + 8, 2);
      CHECK(mid == static_cast<std::uint64_t>(n));
      CHECK(rt::test::rd(c + 10, 2) == 638);                 // frame id
      CHECK(rt::test::rd(c + 12, 4) == mid * 90112 / 1024);  // encoder count
      CHECK(rt::test::rd(c + 16 + 12 * px, 4) == 0xFFFFFFFFULL);
      ++n;
    }
  }
  CHECK(n == 1024);
}
