// Ouster: metadata formats, the real captures of ouster-sdk and
// rust-lidar-utils, and frame assembly under loss / duplicates / reordering /
// restarts on packets built by the firmware manual's layout.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>

#include "ingest/decoding_frame_source.hpp"
#include "ingest/frame_source_factory.hpp"
#include "ingest/ouster_decoder.hpp"
#include "ingest/pcap_stream.hpp"
#include "ouster_packets.hpp"
#include "test_support.hpp"

using namespace rt;

namespace {

struct Capture {
  const char* pcap;
  const char* json;
  int frames_complete;    // whole frames in the capture (SOURCE.txt)
  double median_range_m;  // SOURCE.txt scene check (first return)
};

// SOURCE.txt of ouster-sdk and rust-lidar-utils: one complete frame each, three in lb_n3.
const Capture kCaptures[] = {
    {"ouster-sdk/OS-0-128-U1_v2.3.0_1024x10.pcap", "ouster-sdk/OS-0-128-U1_v2.3.0_1024x10.json", 1, 7.5},
    {"ouster-sdk/OS-0-32-U1_v2.2.0_1024x10.pcap", "ouster-sdk/OS-0-32-U1_v2.2.0_1024x10.json", 1, 4.5},
    {"ouster-sdk/OS-1-128_v2.3.0_1024x10_lb_n3.pcap", "ouster-sdk/OS-1-128_v2.3.0_1024x10.json", 3, 11.4},
    {"ouster-sdk/OS-1-32-G_v2.1.1_1024x10.pcap", "ouster-sdk/OS-1-32-G_v2.1.1_1024x10.json", 1, 13.1},
    {"ouster-sdk/OS-1-64_1024x10_fw20.pcap", "ouster-sdk/OS-1-64_sensor_config_reduced.json", 1, 2.1},
    {"ouster-sdk/OS-2-128-U1_v2.3.0_1024x10.pcap", "ouster-sdk/OS-2-128-U1_v2.3.0_1024x10.json", 1, 13.5},
    {"ouster-sdk/OS-2-32-U0_v2.0.0_1024x10.pcap", "ouster-sdk/OS-2-32-U0_v2.0.0_1024x10.json", 1, 13.7},
    {"rust-lidar-utils/ouster_example.pcap", "rust-lidar-utils/ouster_example.json", 1, 11.9},
};

// Non-zero ranges (first and, for DUAL, second return) counted straight from
// the packet bytes at the manual's offsets: the decoder must emit one point each.
std::size_t valid_pixels(const std::vector<std::uint8_t>& pkt, const OusterMetadata& m) {
  const std::size_t h = static_cast<std::size_t>(m.pixels_per_column);
  std::size_t n = 0;
  for (int c = 0; c < m.columns_per_packet; ++c) {
    const std::uint8_t* col;
    std::size_t px;
    bool valid;
    if (m.profile == OusterProfile::kLegacy) {
      col = pkt.data() + static_cast<std::size_t>(c) * (20 + h * 12);
      std::uint32_t st;
      std::memcpy(&st, col + 16 + h * 12, 4);
      valid = st == 0xFFFFFFFFU;
      px = 12;
    } else {
      px = m.profile == OusterProfile::kRng15Rfl8Nir8 ? 4 : (m.profile == OusterProfile::kRng19Rfl8Sig16Nir16 ? 12 : 16);
      col = pkt.data() + 32 + static_cast<std::size_t>(c) * (12 + h * px);
      valid = (col[10] & 1) != 0;
    }
    if (!valid) continue;
    const std::uint8_t* p0 = col + (m.profile == OusterProfile::kLegacy ? 16 : 12);
    for (std::size_t i = 0; i < h; ++i) {
      const std::uint8_t* p = p0 + i * px;
      std::uint32_t w0 = 0, w1 = 0;
      std::memcpy(&w0, p, px == 4 ? 2 : 4);
      if (px == 16) std::memcpy(&w1, p + 4, 4);
      switch (m.profile) {
        case OusterProfile::kLegacy: n += (w0 & 0xFFFFF) != 0; break;
        case OusterProfile::kRng19Rfl8Sig16Nir16: n += (w0 & 0x7FFFF) != 0; break;
        case OusterProfile::kRng19Rfl8Sig16Nir16Dual: n += ((w0 & 0x7FFFF) != 0) + ((w1 & 0x7FFFF) != 0); break;
        case OusterProfile::kRng15Rfl8Nir8: n += (w0 & 0x7FFF) != 0; break;
      }
    }
  }
  return n;
}


}  // namespace

TEST_CASE("ouster metadata: every shipped file parses with consistent dimensions", "[ingest][ouster][data]") {
  const auto root = rt::test::shared_data();
  RT_REQUIRE_DATA(root / "ouster-sdk");
  for (const auto& c : kCaptures) {
    INFO(c.json);
    const OusterMetadata m = load_ouster_metadata((root / c.json).string());
    CHECK(static_cast<int>(m.beam_altitude_deg.size()) == m.pixels_per_column);
    CHECK(m.columns_per_frame == 1024);
    CHECK(m.window_columns() == 1024);
    CHECK(m.beam_to_lidar[3] > 0.0);
    CHECK(m.lidar_to_sensor[0] == -1.0);  // every shipped file: 180 deg about z
  }
  const auto m = load_ouster_metadata((root / "ouster-sdk/OS-0-32-U1_v2.2.0_1024x10.json").string());
  CHECK(m.profile == OusterProfile::kRng19Rfl8Sig16Nir16Dual);
  CHECK(load_ouster_metadata((root / "ouster-sdk/OS-2-32-U0_v2.0.0_1024x10.json").string()).frame_rate_hz == 20.0);
  CHECK(load_ouster_metadata((root / "ouster-sdk/OS-0-128-U1_v2.3.0_1024x10.json").string()).profile ==
        OusterProfile::kRng15Rfl8Nir8);
}

TEST_CASE("ouster metadata: nested fw 3.x layout from a string", "[ingest][ouster]") {
  const auto m = parse_ouster_metadata(rt::test::small_ouster_metadata(8, 1024, 16));
  CHECK(m.pixels_per_column == 8);
  CHECK(m.profile == OusterProfile::kRng19Rfl8Sig16Nir16);
  CHECK(m.lidar_to_sensor[11] == Approx(38.195));
  CHECK(m.prod_line == "OS-TEST");
  CHECK(m.init_id == 77);
  CHECK(m.packet_size() == 32 + 16 * (12 + 8 * 12) + 32);
}

TEST_CASE("ouster metadata: bad input names the file and the problem", "[ingest][ouster]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(load_ouster_metadata("/nonexistent/meta.json"),
                    Contains("/nonexistent/meta.json") && Contains("cannot open"));
  CHECK_THROWS_WITH(parse_ouster_metadata("{not json", "x.json"), Contains("x.json") && Contains("JSON"));
  CHECK_THROWS_WITH(parse_ouster_metadata(R"({"lidar_mode": "1024x10"})", "y.json"), Contains("beam_altitude_angles"));
  CHECK_THROWS_WITH(
      parse_ouster_metadata(R"({"beam_altitude_angles": [1,2], "beam_azimuth_angles": [1], "lidar_mode": "1024x10"})", "z.json"),
      Contains("z.json") && Contains("expected pixels_per_column"));
  CHECK_THROWS_WITH(
      parse_ouster_metadata(R"({"beam_altitude_angles": [1], "beam_azimuth_angles": [1], "lidar_mode": "1000x10"})", "w.json"),
      Contains("columns_per_frame"));
  std::string bad = rt::test::small_ouster_metadata();
  for (auto k = bad.find("\"RNG19_RFL8_SIG16_NIR16\""); k != std::string::npos; k = bad.find("\"RNG19_RFL8_SIG16_NIR16\"")) {
    bad.replace(k, 24, "\"FUSA_RNG15_RFL8_NIR8_DUAL\"");
  }
  CHECK_THROWS_WITH(parse_ouster_metadata(bad, "p.json"), Contains("udp_profile_lidar"));
  // Integers in number lists: out of int's range or fractional is an error, not an undefined conversion.
  std::string shift = rt::test::small_ouster_metadata();
  shift.replace(shift.find("\"column_window\""), 0, "\"pixel_shift_by_row\": [0, 6e11, 0, 0], ");
  CHECK_THROWS_WITH(parse_ouster_metadata(shift, "s.json"), Contains("s.json") && Contains("pixel_shift_by_row"));
  std::string window = rt::test::small_ouster_metadata();
  window.replace(window.find("\"column_window\": [0, "), 21, "\"column_window\": [0.5, ");
  CHECK_THROWS_WITH(parse_ouster_metadata(window, "c.json"), Contains("c.json") && Contains("column_window"));
}

TEST_CASE("ouster captures: every frame complete, one point per valid pixel, geometry per metadata", "[ingest][ouster][data]") {
  const auto root = rt::test::shared_data();
  RT_REQUIRE_DATA(root / "ouster-sdk");
  for (const auto& c : kCaptures) {
    INFO(c.pcap);
    const OusterMetadata md = load_ouster_metadata((root / c.json).string());
    // Expected points per frame id, counted from the raw bytes.
    std::map<std::uint16_t, std::size_t> pixels;
    std::map<std::uint16_t, int> packets;
    {
      PcapPacketStream s(PcapReplayOptions{.path = (root / c.pcap).string(), .port = 7502, .speed = 0.0});
      Packet p;
      while (s.next(p, std::chrono::milliseconds(0)) == PacketStatus::kPacket) {
        if (p.size != md.packet_size()) continue;
        std::vector<std::uint8_t> v(p.data, p.data + p.size);
        const std::uint16_t fid = md.profile == OusterProfile::kLegacy ? static_cast<std::uint16_t>(v[10] | v[11] << 8)
                                                                       : static_cast<std::uint16_t>(v[2] | v[3] << 8);
        pixels[fid] += valid_pixels(v, md);
        packets[fid] += 1;
      }
    }

    SourceConfig cfg;
    cfg.type = SourceType::kPcap;
    cfg.family = SensorFamily::kOuster;
    cfg.pcap = (root / c.pcap).string();
    cfg.metadata = (root / c.json).string();
    cfg.replay_speed = 0.0;
    cfg.port = 7502;
    auto src = make_frame_source(cfg);
    OusterDecoder geo(md);
    Frame f;
    int complete = 0;
    std::vector<float> ranges;
    for (SourceStatus st;
         (st = src->next(f, std::chrono::milliseconds(100))) != SourceStatus::kEnd;) {  // a slow build may time out: go on
      if (st != SourceStatus::kFrame) continue;
      if (f.completeness < 1.0F) {
        // Only the head/tail of a capture may be partial.
        CHECK(packets[static_cast<std::uint16_t>(f.sensor_frame_id)] < 64);
        continue;
      }
      ++complete;
      CHECK(packets[static_cast<std::uint16_t>(f.sensor_frame_id)] == 64);
      CHECK(f.points.size() == pixels[static_cast<std::uint16_t>(f.sensor_frame_id)]);
      // Geometry: undo lidar->sensor, then each point's elevation seen from
      // its beam origin (on the circle of radius bx at the column's encoder
      // angle, estimated from the point's own azimuth) must be its beam's
      // altitude angle.
      const auto& T = md.lidar_to_sensor;
      std::size_t far = 0, bad = 0;
      for (std::size_t k = 0; k < f.points.size(); ++k) {
        const double x = f.points.x[k] * 1e3 - T[3], y = f.points.y[k] * 1e3 - T[7], z = f.points.z[k] * 1e3 - T[11];
        const double lx = T[0] * x + T[4] * y + T[8] * z, ly = T[1] * x + T[5] * y + T[9] * z, lz = T[2] * x + T[6] * y + T[10] * z;
        const double r = std::sqrt(lx * lx + ly * ly + lz * lz);
        ranges.push_back(static_cast<float>(r * 1e-3));
        if (r < 10000.0) continue;
        ++far;
        const int ring = f.points.ring[k];
        const double te = std::atan2(ly, lx) + md.beam_azimuth_deg[ring] * M_PI / 180.0;
        const double ox = md.beam_to_lidar[3] * std::cos(te), oy = md.beam_to_lidar[3] * std::sin(te);
        const double elev = std::atan2(lz - md.beam_to_lidar[11], std::hypot(lx - ox, ly - oy)) * 180.0 / M_PI;
        if (std::abs(elev - md.beam_altitude_deg[ring]) > 0.02) ++bad;
      }
      CHECK(far > 100);
      CHECK(bad == 0);
      // Sensor time only when the sensor's clock was set (PTP/GPS); the SDK captures ran on the internal clock.
      if (f.time_source == TimeSource::kSensor) CHECK(plausible_epoch_ns(f.stamp_ns));
      if (std::string(c.pcap).find("ouster-sdk") != std::string::npos) CHECK(f.time_source == TimeSource::kHost);
    }
    CHECK(complete == c.frames_complete);
    CHECK(src->counters().refused_total() == 0);
    REQUIRE(!ranges.empty());
    std::nth_element(ranges.begin(), ranges.begin() + static_cast<long>(ranges.size() / 2), ranges.end());
    const double med = ranges[ranges.size() / 2];
    // SOURCE.txt's medians are of first returns only (and over the whole capture): 15 % slack.
    CHECK(med == Approx(c.median_range_m).epsilon(0.15));
  }
}

TEST_CASE("ouster decoder: xyz follows the manual's formula", "[ingest][ouster]") {
  const auto md = parse_ouster_metadata(rt::test::small_ouster_metadata(4, 1024, 16));
  OusterDecoder d(md);
  for (int beam = 0; beam < 4; ++beam) {
    for (int mid : {0, 100, 511, 800}) {
      const double r = 12345.0;
      const double te = 2 * M_PI * (1.0 - mid / 1024.0), ta = -2 * M_PI * md.beam_azimuth_deg[beam] / 360.0,
                   phi = 2 * M_PI * md.beam_altitude_deg[beam] / 360.0, n = 15.806;
      const double xl = (r - n) * std::cos(te + ta) * std::cos(phi) + n * std::cos(te);
      const double yl = (r - n) * std::sin(te + ta) * std::cos(phi) + n * std::sin(te);
      const double zl = (r - n) * std::sin(phi);
      float x, y, z;
      d.xyz(beam, mid, r, x, y, z);
      CHECK(x == Approx(-xl * 1e-3).margin(1e-3));
      CHECK(y == Approx(-yl * 1e-3).margin(1e-3));
      CHECK(z == Approx((zl + 38.195) * 1e-3).margin(1e-3));
    }
  }
}

namespace {
struct Fed {
  std::vector<Frame> frames;
  std::size_t refused = 0;
};
Fed feed_all(OusterDecoder& d, const std::vector<std::vector<std::uint8_t>>& pkts, bool flush = true) {
  Fed out;
  std::int64_t t = 1;
  for (const auto& p : pkts) {
    if (d.feed(p.data(), p.size(), t++)) ++out.refused;
    Frame f;
    while (d.pop_frame(f)) out.frames.push_back(f);
  }
  if (flush) d.flush();
  Frame f;
  while (d.pop_frame(f)) out.frames.push_back(f);
  return out;
}
}  // namespace

TEST_CASE("ouster assembly: loss, duplicates, reordering, restart", "[ingest][ouster]") {
  constexpr int kBeams = 4, kCols = 512, kCpp = 16, kPkts = kCols / kCpp;
  const auto md = parse_ouster_metadata(rt::test::small_ouster_metadata(kBeams, kCols, kCpp));
  auto frame_packets = [&](std::uint16_t fid) {
    std::vector<std::vector<std::uint8_t>> v;
    for (int k = 0; k < kPkts; ++k) v.push_back(rt::test::rng19_packet(kBeams, kCpp, fid, k * kCpp, 10000));
    return v;
  };
  SECTION("whole frames, sensor time used") {
    OusterDecoder d(md);
    auto pk = frame_packets(5);
    auto more = frame_packets(6);
    pk.insert(pk.end(), more.begin(), more.end());
    const auto r = feed_all(d, pk);
    REQUIRE(r.frames.size() == 2);
    CHECK(r.frames[0].completeness == 1.0F);
    CHECK(r.frames[0].points.size() == static_cast<std::size_t>(kBeams * kCols));
    CHECK(r.frames[0].time_source == TimeSource::kSensor);
    CHECK(r.frames[0].stamp_ns == 1700000000000000000LL);
    CHECK(r.frames[0].points.t_offset_ns.back() == 511U * 195312U);
    CHECK(d.packets_lost() == 0);
  }
  SECTION("a lost packet: incomplete frame, gap counted") {
    OusterDecoder d(md);
    auto pk = frame_packets(5);
    pk.erase(pk.begin() + 7);
    auto more = frame_packets(6);
    pk.insert(pk.end(), more.begin(), more.end());
    const auto r = feed_all(d, pk);
    REQUIRE(r.frames.size() == 2);
    CHECK(r.frames[0].completeness == Approx(31.0 / 32.0));
    CHECK(r.frames[0].points.size() == static_cast<std::size_t>(kBeams * (kCols - kCpp)));
    CHECK(r.frames[1].completeness == 1.0F);
    CHECK(d.packets_lost() == 1);
  }
  SECTION("duplicates and reordering inside a frame change nothing") {
    OusterDecoder d(md);
    auto pk = frame_packets(9);
    std::swap(pk[3], pk[4]);
    std::swap(pk[10], pk[12]);
    pk.insert(pk.begin() + 20, pk[19]);
    pk.push_back(pk[0]);  // a late duplicate after the frame completed: ignored
    const auto r = feed_all(d, pk);
    REQUIRE(r.frames.size() == 1);
    CHECK(r.frames[0].completeness == 1.0F);
    CHECK(r.frames[0].points.size() == static_cast<std::size_t>(kBeams * kCols));
    CHECK(d.packets_ignored() == 2);
  }
  SECTION("sensor restart: frame id resets mid-frame") {
    OusterDecoder d(md);
    auto pk = frame_packets(4000);
    pk.resize(10);
    auto fresh = frame_packets(0);
    pk.insert(pk.end(), fresh.begin(), fresh.end());
    const auto r = feed_all(d, pk);
    REQUIRE(r.frames.size() == 2);
    CHECK(r.frames[0].sensor_frame_id == 4000);
    CHECK(r.frames[0].completeness == Approx(10.0 / 32.0));
    CHECK(r.frames[1].sensor_frame_id == 0);
    CHECK(r.frames[1].completeness == 1.0F);
  }
  SECTION("refusals: size, packet type, column id") {
    OusterDecoder d(md);
    auto p = rt::test::rng19_packet(kBeams, kCpp, 1, 0, 10000);
    CHECK(d.feed(p.data(), 10, 0) == RefusalReason::kTooShort);
    CHECK(d.feed(p.data(), p.size() - 1, 0) == RefusalReason::kWrongSize);
    auto q = p;
    q[0] = 7;
    CHECK(d.feed(q.data(), q.size(), 0) == RefusalReason::kBadHeader);
    auto b = rt::test::rng19_packet(kBeams, kCpp, 1, kCols - 8, 10000);  // column ids beyond W
    CHECK(d.feed(b.data(), b.size(), 0) == RefusalReason::kBadField);
    CHECK(!d.feed(p.data(), p.size(), 0).has_value());
  }
}

TEST_CASE("ouster: frame_due_host_ns: the window still to come at 90 % of the column rate", "[ingest][ouster]") {
  constexpr int kBeams = 4, kCols = 512, kCpp = 16;
  OusterDecoder d(parse_ouster_metadata(rt::test::small_ouster_metadata(kBeams, kCols, kCpp)));
  CHECK(d.frame_due_host_ns() == 0);  // nothing received yet
  constexpr std::int64_t kHost = 1700000000000000000LL;
  const std::int64_t col = 1000000000LL / (10 * kCols) / 10 * 9;  // 512x10: 195312 ns a column, 90 %
  auto p = rt::test::rng19_packet(kBeams, kCpp, 3, 0, 10000);
  REQUIRE_FALSE(d.feed(p.data(), p.size(), kHost).has_value());
  CHECK(d.frame_due_host_ns() == kHost + col * (kCols - kCpp));  // columns 16..511 to come
  for (int k = 1; k < kCols / kCpp; ++k) {
    p = rt::test::rng19_packet(kBeams, kCpp, 3, k * kCpp, 10000);
    REQUIRE_FALSE(d.feed(p.data(), p.size(), kHost + k).has_value());
  }
  Frame f;
  CHECK(d.pop_frame(f));
  CHECK(d.frame_due_host_ns() == kHost + kCols / kCpp - 1 + col * kCols);  // finished: the next frame's window, a revolution on
}

TEST_CASE("ouster: incomplete-frame policy drops and counts", "[ingest][ouster][data]") {
  const auto root = rt::test::shared_data();
  RT_REQUIRE_DATA(root / "rust-lidar-utils");
  SourceConfig cfg;
  cfg.type = SourceType::kPcap;
  cfg.pcap = (root / "rust-lidar-utils/ouster_example.pcap").string();
  cfg.metadata = (root / "rust-lidar-utils/ouster_example.json").string();
  cfg.replay_speed = 0.0;
  for (auto policy : {IncompleteFrames::kPublish, IncompleteFrames::kDrop}) {
    cfg.incomplete_frames = policy;
    auto src = make_frame_source(cfg);
    Frame f;
    int n = 0;
    for (SourceStatus st;
         (st = src->next(f, std::chrono::milliseconds(100))) != SourceStatus::kEnd;)  // a slow build may time out: go on
      if (st == SourceStatus::kFrame) ++n;
    const auto& c = src->counters();
    CHECK(c.frames_incomplete.load() == 2);  // the head (14 packets) and tail (22 packets)
    CHECK(c.packets_received.load() == 100);
    CHECK(c.refused_total() == 0);
    if (policy == IncompleteFrames::kDrop) {
      CHECK(n == 1);
      CHECK(c.frames_dropped_incomplete.load() == 2);
    } else {
      CHECK(n == 3);
      CHECK(c.frames_dropped_incomplete.load() == 0);
    }
    CHECK(c.packets_dropped.load() == (64 - 14) + (64 - 22));
  }
}
