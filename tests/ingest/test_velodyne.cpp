// Velodyne: calibration files, nebula recordings against nebula's reference
// clouds, and the rust-lidar-utils captures.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "ingest/frame_source_factory.hpp"
#include "ingest/pcap_stream.hpp"
#include "ingest/pcd_io.hpp"
#include "ingest/velodyne_decoder.hpp"
#include "point_match.hpp"
#include "test_support.hpp"
#include "velodyne_packets.hpp"

using namespace rt;
using rt::test::vlp16_packet;

namespace {

std::vector<Frame> decode_all(const SourceConfig& cfg, IngestCounters const** counters_out = nullptr,
                              std::unique_ptr<FrameSource>* keep = nullptr) {
  auto src = make_frame_source(cfg);
  std::vector<Frame> frames;
  Frame f;
  for (SourceStatus st;
       (st = src->next(f, std::chrono::milliseconds(100))) != SourceStatus::kEnd;)  // a slow build may time out: go on
    if (st == SourceStatus::kFrame) frames.push_back(f);
  if (counters_out && keep) {
    *keep = std::move(src);
    *counters_out = &(*keep)->counters();
  }
  return frames;
}

SourceConfig velodyne_pcap(const std::filesystem::path& pcap, const std::filesystem::path& cal, const char* model) {
  SourceConfig c;
  c.type = SourceType::kPcap;
  c.family = SensorFamily::kVelodyne;
  c.velodyne_model = model;
  c.pcap = pcap.string();
  c.metadata = cal.string();
  c.replay_speed = 0;
  c.port = 2368;
  return c;
}

// Best both-ways match of any decoded frame against the reference cloud.
std::pair<double, double> best_match(const std::vector<Frame>& frames, const PointCloud& ref) {
  double best_a = 0, best_b = 0;
  for (const auto& f : frames) {
    if (f.points.size() < ref.size() / 2 || f.points.size() > ref.size() * 3) continue;
    const double ours_in_ref = rt::test::fraction_matched(f.points, ref, 0.01F);
    const double ref_in_ours = rt::test::fraction_matched(ref, f.points, 0.01F);
    if (std::min(ours_in_ref, ref_in_ours) > std::min(best_a, best_b)) {
      best_a = ours_in_ref;
      best_b = ref_in_ours;
    }
  }
  return {best_a, best_b};
}

}  // namespace

TEST_CASE("velodyne calibration: shipped files parse, bad files are named", "[ingest][velodyne][data]") {
  const auto root = rt::test::shared_data() / "velodyne-calibration-ros-drivers";
  RT_REQUIRE_DATA(root);
  CHECK(load_velodyne_calibration((root / "VLP16db.yaml").string()).lasers.size() == 16);
  CHECK(load_velodyne_calibration((root / "32db.yaml").string()).lasers.size() == 32);
  CHECK(load_velodyne_calibration((root / "VeloView-VLP-32C.yaml").string()).lasers.size() == 32);
  CHECK(load_velodyne_calibration((root / "VLS128.yaml").string()).lasers.size() == 128);
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(load_velodyne_calibration("/nonexistent/v.yaml"), Contains("/nonexistent/v.yaml"));
  CHECK_THROWS_WITH(parse_velodyne_calibration("foo: 1", "a.yaml"), Contains("a.yaml") && Contains("lasers"));
  CHECK_THROWS_WITH(VelodyneDecoder(VelodyneModel::kVLS128, load_velodyne_calibration((root / "VLP16db.yaml").string())),
                    Contains("16 lasers"));
}

TEST_CASE("velodyne nebula VLP-16 dual: matches the reference cloud", "[ingest][velodyne][data]") {
  const auto dir = rt::test::shared_data() / "nebula/velodyne_vlp16";
  RT_REQUIRE_DATA(dir);
  // SOURCE.txt: scan_phase 0, min_range 0.3, max_range 300, cloud angles 0..359.
  auto cfg = velodyne_pcap(dir / "DERIVED_velodyne_vlp16_from_bag.pcap", dir / "VLP16.yaml", "VLP16");
  cfg.min_range_m = 0.3;
  cfg.max_range_m = 300;
  cfg.fov_min_deg = 0;
  cfg.fov_max_deg = 359;
  PointCloud ref;
  read_pcd((dir / "1673400472138016708.pcd").string(), ref);
  REQUIRE(ref.size() == 14831);
  {
    // By the manual's firing times.
    const auto [a, b] = best_match(decode_all(cfg), ref);
    std::printf("VLP-16 dual, manual azimuths: ours in reference %.4f, reference in ours %.4f\n", a, b);
    // Requirement, not today's figure: the manual's firing times and the
    // ROS convention give the same cloud for 9 points in 10 within 1 cm (the
    // rest sit a firing-time step apart); a wrong laser table or azimuth
    // matches far less. The exact match is the ROS-azimuth case below.
    CHECK(a >= 0.90);
    CHECK(b >= 0.90);
  }
  // As the ROS driver / nebula interpolate (the reference's own convention).
  cfg.velodyne_ros_azimuth = true;
  const auto frames = decode_all(cfg);
  const auto [a, b] = best_match(frames, ref);
  std::printf("VLP-16 dual, ROS azimuths: ours in reference %.4f, reference in ours %.4f\n", a, b);
  CHECK(a >= 0.999);  // measured 1.0000 / 1.0000
  CHECK(b >= 0.999);
  bool exact_count = false;
  for (const auto& f : frames) exact_count = exact_count || f.points.size() == ref.size();
  CHECK(exact_count);  // duplicate dual returns folded as nebula does
}

TEST_CASE("velodyne nebula VLS-128: matches the reference cloud", "[ingest][velodyne][data]") {
  const auto dir = rt::test::shared_data() / "nebula/velodyne_vls128";
  RT_REQUIRE_DATA(dir);
  auto cfg = velodyne_pcap(dir / "DERIVED_velodyne_vls128_from_bag.pcap", dir / "VLS128.yaml", "VLS128");
  cfg.min_range_m = 0.3;
  cfg.max_range_m = 300;
  cfg.fov_min_deg = 0;
  cfg.fov_max_deg = 359;
  cfg.velodyne_ros_azimuth = true;
  const auto frames = decode_all(cfg);
  PointCloud ref;
  read_pcd((dir / "1585897255376374245.pcd").string(), ref);
  REQUIRE(ref.size() == 208680);
  {
    const auto [a, b] = best_match(frames, ref);
    // Whole clouds: the misses all lie within 8 deg of the cut (see below), so
    // the requirement follows from that band's share of the points, not from
    // today's figures (printed above the checks).
    const double band =
        1.0 - static_cast<double>(rt::test::outside_azimuth_band(ref, 0.0, 8.0).size()) / static_cast<double>(ref.size());
    std::printf("VLS-128, ROS azimuths, whole cloud: ours in reference %.4f, reference in ours %.4f (band %.4f)\n", a, b, band);
    REQUIRE(band > 0.0);
    REQUIRE(band < 0.1);
    CHECK(a >= 0.999 * (1.0 - band) - 0.005);  // 0.005: our frame's band share differs from the reference's
    CHECK(b >= 0.999 * (1.0 - band));
  }
  // We cut each laser's revolution at its own corrected azimuth (spin_scan.hpp).
  // nebula's VLS-128 decoder cuts by packet: the packet whose block azimuths
  // cross the cut (when the crossing falls between packets, the first packet
  // after it) stays whole in the old scan, and then only the trailing points with a corrected azimuth in
  // [0, 2) deg move to the next scan (its phase test compares whole degrees
  // with pi/2). Near the cut, the reference therefore holds some lasers' points
  // from the other revolution (the same surfaces, 2-20 cm apart from one
  // revolution to the next). Laser azimuth offsets reach +-6.35 deg and a packet spans 0.6 deg,
  // so the clouds are compared outside +-8 deg of the cut: measured 1.0000 / 1.0000.
  const PointCloud ref_cmp = rt::test::outside_azimuth_band(ref, 0.0, 8.0);
  std::vector<Frame> cmp = frames;
  for (auto& f : cmp) f.points = rt::test::outside_azimuth_band(f.points, 0.0, 8.0);
  const auto [a, b] = best_match(cmp, ref_cmp);
  std::printf("VLS-128, ROS azimuths, outside +-8 deg of the cut: ours in reference %.4f, reference in ours %.4f\n", a, b);
  CHECK(a >= 0.999);
  CHECK(b >= 0.999);
}

namespace {
// Median range [m] and the share of points per laser seen in a frame.
double median_range(const PointCloud& p) {
  std::vector<float> r(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) r[i] = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
  std::nth_element(r.begin(), r.begin() + static_cast<long>(r.size() / 2), r.end());
  return r[r.size() / 2];
}
}  // namespace

TEST_CASE("velodyne rust-lidar-utils + nebula VLP-32C: no refusals, plausible frames", "[ingest][velodyne][data]") {
  const auto root = rt::test::shared_data();
  RT_REQUIRE_DATA(root / "rust-lidar-utils");
  const auto cal = root / "velodyne-calibration-ros-drivers";
  struct Case {
    std::filesystem::path pcap, yaml;
    const char* model;
    double median_m;  // SOURCE.txt scene check
    bool whole_frame;
    double cut_deg;
  };
  const Case cases[] = {
      // SOURCE.txt: ~1.1 revolutions, one full 360 deg frame inside; median 9.4 m.
      {root / "rust-lidar-utils/velodyne_vlp16.pcap", cal / "VLP16db.yaml", "VLP16", 9.4, true,
       260.0},  // cut inside 250.35 -> 360 -> 290.8
      // Really an HDL-32E; a partial revolution of ~215 deg crossing 0 deg.
      {root / "rust-lidar-utils/velodyne_vlp32.pcap", cal / "32db.yaml", "HDL32E", 9.4, false, 0.0},
      // Front half only (270..90 deg) in the recording; median 3.6 m.
      {root / "nebula/velodyne_vlp32c/DERIVED_velodyne_vlp32c_from_bag.pcap", root / "nebula/velodyne_vlp32c/VLP32.yaml",
       "VLP32C", 3.6, false, 180.0},
  };
  for (const auto& c : cases) {
    INFO(c.pcap.string());
    REQUIRE(std::filesystem::exists(c.pcap));  // the data folder is there: a missing case is an error, not a skip
    auto cfg = velodyne_pcap(c.pcap, c.yaml, c.model);
    cfg.cut_azimuth_deg = c.cut_deg;
    std::unique_ptr<FrameSource> keep;
    const IngestCounters* counters = nullptr;
    const auto frames = decode_all(cfg, &counters, &keep);
    REQUIRE(counters != nullptr);
    CHECK(counters->refused_total() == 0);
    CHECK(counters->packets_dropped.load() == 0);
    REQUIRE(!frames.empty());
    PointCloud all;
    int whole = 0;
    for (const auto& f : frames) {
      if (f.completeness >= 0.999F) ++whole;
      for (std::size_t i = 0; i < f.points.size(); ++i) all.push_back(f.points.x[i], f.points.y[i], f.points.z[i]);
      CHECK(f.time_source == TimeSource::kHost);
    }
    if (c.whole_frame) CHECK(whole >= 1);
    CHECK(median_range(all) == Approx(c.median_m).epsilon(0.2));
  }
}

namespace {
VelodyneCalibration flat16() {
  VelodyneCalibration c;
  c.origin = "test";
  for (int i = 0; i < 16; ++i) c.lasers.push_back({.vert_correction = (i - 8) * 0.0349});
  return c;
}
}  // namespace

TEST_CASE("velodyne assembly: cut, loss, duplicates, reordering, restart", "[ingest][velodyne]") {
  VelodyneDecoder d(VelodyneModel::kVLP16, flat16());
  std::vector<Frame> frames;
  auto feed = [&](int az, std::uint32_t ts) {
    const auto p = vlp16_packet(az, ts);
    REQUIRE_FALSE(d.feed(p.data(), p.size(), 1).has_value());
    Frame f;
    while (d.pop_frame(f)) frames.push_back(f);
  };
  // Two revolutions of 75 packets (4.8 deg each); packet 20 of the second is lost,
  // packet 30 duplicated, packets 40 and 41 swapped.
  std::uint32_t ts = 1000;
  for (int k = 0; k < 75; ++k) feed(k * 480, ts += 1327);
  for (int k = 0; k < 75; ++k) {
    if (k == 20) continue;
    if (k == 40) {
      feed(41 * 480, ts + 1327);
      feed(40 * 480, ts);
      ts += 2 * 1327;
      ++k;
      continue;
    }
    feed(k * 480, ts += 1327);
    if (k == 30) feed(k * 480, ts);
  }
  // A restart: the azimuth jumps back mid-revolution.
  for (int k = 0; k < 10; ++k) feed(k * 480, ts += 1327);
  d.flush();
  Frame f;
  while (d.pop_frame(f)) frames.push_back(f);
  REQUIRE(frames.size() >= 3);
  CHECK(frames[0].completeness == 1.0F);
  CHECK(frames[0].points.size() == 75U * 12U * 32U);
  CHECK(frames[1].points.size() == 74U * 12U * 32U);  // the lost packet is missing, the duplicate not doubled
  CHECK(frames[1].completeness < 1.0F);
  CHECK(frames[1].completeness > 0.97F);
  CHECK(d.packets_lost() == 1);
  CHECK(d.packets_ignored() == 1);
  CHECK(frames.back().completeness < 0.2F);  // the restart's short frame
  CHECK(frames[0].time_source == TimeSource::kHost);
  CHECK(frames[0].points.t_offset_ns.back() > 74U * 1327000U);
}

TEST_CASE("velodyne: frame_due_host_ns from the revolution still to come at the measured period", "[ingest][velodyne]") {
  VelodyneDecoder d(VelodyneModel::kVLP16, flat16());
  // 75 packets of 4.8 deg a revolution, 1327 us apart: a 99.5 ms period.
  constexpr std::int64_t kPacketNs = 1327000;
  std::int64_t host = 1700000000000000000LL;
  std::uint32_t ts = 1000;
  Frame f;
  auto feed = [&](int k) {
    const auto p = vlp16_packet((k * 480) % 36000, ts += 1327);
    REQUIRE_FALSE(d.feed(p.data(), p.size(), host += kPacketNs).has_value());
    while (d.pop_frame(f)) {
    }
  };
  for (int k = 0; k < 75 * 2; ++k) feed(k);
  CHECK(d.frame_due_host_ns() == 0);  // one period measured: not yet trusted
  for (int k = 0; k < 75; ++k) feed(k);
  for (int k = 0; k < 30; ++k) feed(k);  // 30 of 75 packets into the revolution
  const double period = 75.0 * static_cast<double>(kPacketNs);
  const auto due = static_cast<double>(d.frame_due_host_ns() - host);
  // The cut is at 0 deg: 45 packets still to come, of which 90 % counts.
  CHECK(due > 0.9 * period * 44.0 / 75.0);
  CHECK(due < 0.9 * period * 46.0 / 75.0);
}

TEST_CASE("velodyne: the AVX2 and baseline builds of the block decode agree bit for bit", "[ingest][velodyne][data]") {
  const auto dir = rt::test::shared_data() / "nebula/velodyne_vls128";
  RT_REQUIRE_DATA(dir);
  if (!VelodyneDecoder::avx2_supported()) {
    WARN("SKIPPED: no AVX2 build or CPU support");
    return;
  }
  const auto cal = load_velodyne_calibration((dir / "VLS128.yaml").string());
  for (const bool ros : {false, true}) {
    SpinOptions so;
    so.ros_compatible_azimuth = ros;
    so.min_range_m = 0.3;
    so.fov_min_deg = 10;
    so.fov_max_deg = 350;
    VelodyneDecoder wide(VelodyneModel::kVLS128, cal, so), base(VelodyneModel::kVLS128, cal, so);
    base.use_avx2(false);
    // Twice over: the second pass's stamps jump back, so frames across the
    // seam take the saturated point times too.
    PcapPacketStream s(PcapReplayOptions{
        .path = (dir / "DERIVED_velodyne_vls128_from_bag.pcap").string(), .port = 2368, .speed = 0, .loop = true});
    Packet p;
    Frame a, b;
    std::size_t frames = 0, saturated = 0;
    for (int k = 0; k < 3600 && s.next(p, std::chrono::milliseconds(0)) == PacketStatus::kPacket; ++k) {
      (void)wide.feed(p.data, p.size, p.host_time_ns);
      (void)base.feed(p.data, p.size, p.host_time_ns);
      while (wide.pop_frame(a)) {
        REQUIRE(base.pop_frame(b));
        ++frames;
        REQUIRE(a.points.size() == b.points.size());
        const auto n = a.points.size();
        CHECK(std::memcmp(a.points.x.data(), b.points.x.data(), n * sizeof(float)) == 0);
        CHECK(std::memcmp(a.points.y.data(), b.points.y.data(), n * sizeof(float)) == 0);
        CHECK(std::memcmp(a.points.z.data(), b.points.z.data(), n * sizeof(float)) == 0);
        CHECK(a.points.intensity == b.points.intensity);
        CHECK(a.points.ring == b.points.ring);
        CHECK(a.points.t_offset_ns == b.points.t_offset_ns);
        CHECK(a.completeness == b.completeness);
        saturated += static_cast<std::size_t>(std::count(a.points.t_offset_ns.begin(), a.points.t_offset_ns.end(), 0xFFFFFFFFU));
      }
    }
    CHECK(frames >= 6);  // the capture holds 3 whole revolutions and parts
    CHECK(saturated > 0);
  }
}

TEST_CASE("velodyne refusals", "[ingest][velodyne]") {
  VelodyneDecoder d(VelodyneModel::kVLP16, flat16());
  auto p = vlp16_packet(0, 5);
  CHECK(d.feed(p.data(), 100, 0) == RefusalReason::kTooShort);
  CHECK(d.feed(p.data(), 1207, 0) == RefusalReason::kWrongSize);
  auto q = p;
  q[500] = 0x12;  // block 5 flag
  CHECK(d.feed(q.data(), q.size(), 0) == RefusalReason::kBadHeader);
  q = p;
  q[2] = 0xFF;
  q[3] = 0xFF;  // azimuth 655.35 deg
  CHECK(d.feed(q.data(), q.size(), 0) == RefusalReason::kBadField);
}

TEST_CASE("velodyne timing tables: the VLP-32C manual's firing sequence", "[ingest][velodyne]") {
  // VLP-32C user manual (firing sequence timing): the lasers fire in pairs,
  // packet channels 2k and 2k+1 together; a pair every 2.304 us; 16 pairs
  // and an 18.432 us recharge make the 55.296 us firing sequence of a block.
  constexpr auto m = VelodyneModel::kVLP32C;
  CHECK(velodyne_block_period_us(m) == Approx(55.296).margin(1e-9));
  for (int k = 0; k < 16; ++k) {
    INFO("pair " << k);
    CHECK(velodyne_slot_time_us(m, 2 * k) == velodyne_slot_time_us(m, 2 * k + 1));
    CHECK(velodyne_slot_time_us(m, 2 * k) == Approx(2.304 * k).margin(1e-9));
  }
  CHECK(velodyne_slot_time_us(m, 0) == 0.0);
  const double recharge = velodyne_block_period_us(m) - (velodyne_slot_time_us(m, 31) + 2.304);
  CHECK(recharge == Approx(18.432).margin(1e-9));
  // The other manuals' tables, by their stated figures.
  CHECK(velodyne_slot_time_us(VelodyneModel::kVLP16, 15) == Approx(15 * 2.304).margin(1e-9));
  CHECK(velodyne_slot_time_us(VelodyneModel::kVLP16, 16) == Approx(55.296).margin(1e-9));  // the block's second sequence
  CHECK(velodyne_block_period_us(VelodyneModel::kVLP16) == Approx(2 * 55.296).margin(1e-9));
  CHECK(velodyne_slot_time_us(VelodyneModel::kHDL32E, 31) == Approx(31 * 1.152).margin(1e-9));
  CHECK(velodyne_block_period_us(VelodyneModel::kHDL32E) == Approx(46.08).margin(1e-9));
  CHECK(velodyne_slot_time_us(VelodyneModel::kVLS128, 63) == Approx(7 * 2.665).margin(1e-9));
  CHECK(velodyne_slot_time_us(VelodyneModel::kVLS128, 64) == Approx(9 * 2.665).margin(1e-9));  // after the maintenance gap
}

namespace {
VelodyneCalibration flat32() {
  VelodyneCalibration c;
  c.origin = "test";
  for (int i = 0; i < 32; ++i) c.lasers.push_back({.vert_correction = (i - 16) * 0.01});
  return c;
}
}  // namespace

TEST_CASE("velodyne VLP-32C: point times and azimuths follow the firing table", "[ingest][velodyne]") {
  for (const bool ros : {false, true}) {
    INFO((ros ? "ROS azimuths" : "manual azimuths"));
    SpinOptions so;
    so.ros_compatible_azimuth = ros;
    so.cut_azimuth_deg = 180;
    VelodyneDecoder d(VelodyneModel::kVLP32C, flat32(), so);
    // One revolution of 0.4 deg blocks (75 packets of 4.8 deg), then the cut.
    std::uint32_t ts = 1000;
    Frame f;
    bool got = false;
    for (int k = 0; k < 160 && !got; ++k) {
      auto p = rt::test::vlp16_packet((18000 + k * 480) % 36000, ts += 663);
      p[1205] = 0x28;
      REQUIRE_FALSE(d.feed(p.data(), p.size(), 1).has_value());
      got = d.pop_frame(f);
    }
    REQUIRE(got);
    REQUIRE(f.points.size() > 32U * 12U);
    // The frame's first block: 32 points, one a channel, in channel order.
    const double period = velodyne_block_period_us(VelodyneModel::kVLP32C);
    const double step_deg = 0.4;  // between blocks
    const double az0 = std::atan2(f.points.y[0], f.points.x[0]);
    for (std::size_t j = 0; j < 32; ++j) {
      INFO("channel " << j);
      REQUIRE(f.points.ring[j] == j);
      const double t_us = velodyne_slot_time_us(VelodyneModel::kVLP32C, static_cast<int>(j));
      // Point times in whole microseconds after the frame's first point.
      CHECK(f.points.t_offset_ns[j] == static_cast<std::uint32_t>(t_us) * 1000U);
      // The azimuth: the block's, plus the firing time's share of the step to
      // the next block by the manual; none in the ROS drivers' convention.
      const double shift_deg = std::remainder(std::atan2(f.points.y[j], f.points.x[j]) - az0, 2 * 3.14159265358979323846) *
                               180.0 / 3.14159265358979323846;
      CHECK(-shift_deg == Approx(ros ? 0.0 : step_deg * t_us / period).margin(0.006));  // azimuths rounded to 0.01 deg
    }
  }
}

namespace {
// An independent reference decode of a VLP-32C single-return capture, point
// by point in double precision, in the convention of nebula's VLP-32C decoder
// (the decoder the recording's SOURCE.txt names): every laser at its block's
// azimuth, minus the laser's rot_correction; range gate min < r < max; the
// field of view tested on the block's azimuth. One cloud per scan: with
// `by_packet`, a new scan begins with the packet whose first block has
// crossed the scan phase (nebula's cut: the packet that crosses it stays
// whole in the old scan); otherwise with the first block past the phase.
std::vector<PointCloud> reference_vlp32c(const std::filesystem::path& pcap, const VelodyneCalibration& cal, double min_r,
                                         double max_r, int fov_lo, int fov_hi, int phase, bool by_packet) {
  constexpr double kRad = 3.14159265358979323846 / 18000.0;  // per 0.01 deg
  std::vector<PointCloud> scans(1);
  PcapPacketStream s(PcapReplayOptions{.path = pcap.string(), .port = 2368, .speed = 0, .loop = false});
  Packet p;
  int last_az = -1;
  while (s.next(p, std::chrono::milliseconds(0)) == PacketStatus::kPacket) {
    if (p.size != 1206) continue;
    // Past the phase since the last packet or block (angles measured from the phase).
    auto crossed = [&](int az) {
      const bool c = last_az >= 0 && (az - phase + 36000) % 36000 < (last_az - phase + 36000) % 36000 && !scans.back().empty();
      last_az = az;
      return c;
    };
    if (by_packet && crossed(p.data[2] | (p.data[3] << 8))) scans.emplace_back();
    for (int b = 0; b < 12; ++b) {
      const std::uint8_t* blk = p.data + b * 100;
      const int az = blk[2] | (blk[3] << 8);
      if (!by_packet && crossed(az)) scans.emplace_back();
      const bool in_fov = fov_lo <= fov_hi ? (az >= fov_lo && az <= fov_hi) : (az >= fov_lo || az <= fov_hi);
      for (int j = 0; j < 32; ++j) {
        const std::uint8_t* q = blk + 4 + j * 3;
        const int raw = q[0] | (q[1] << 8);
        if (raw == 0 || !in_fov) continue;
        const VelodyneLaser& L = cal.lasers[static_cast<std::size_t>(j)];
        const double r = raw * 0.004 + L.dist_correction;
        if (!(r > min_r && r < max_r)) continue;
        const double a = az * kRad - L.rot_correction;
        const double xy = r * std::cos(L.vert_correction) - L.vert_offset * std::sin(L.vert_correction);
        // Velodyne's frame (x right, y forward) turned to x forward, y left.
        const double vx = xy * std::sin(a) - L.horiz_offset * std::cos(a);
        const double vy = xy * std::cos(a) + L.horiz_offset * std::sin(a);
        scans.back().push_back(static_cast<float>(vy), static_cast<float>(-vx),
                               static_cast<float>(r * std::sin(L.vert_correction) + L.vert_offset * std::cos(L.vert_correction)));
      }
    }
  }
  return scans;
}
}  // namespace

TEST_CASE("velodyne nebula VLP-32C: matches an independent reference decode", "[ingest][velodyne][data]") {
  const auto dir = rt::test::shared_data() / "nebula/velodyne_vlp32c";
  RT_REQUIRE_DATA(dir);
  const auto pcap = dir / "DERIVED_velodyne_vlp32c_from_bag.pcap";
  // SOURCE.txt: the reference's test parameters: VLP32.yaml, scan_phase 180,
  // min_range 0.4, max_range 50, cloud angles 270..90, single strongest.
  auto cfg = velodyne_pcap(pcap, dir / "VLP32.yaml", "VLP32C");
  cfg.cut_azimuth_deg = 180;
  cfg.min_range_m = 0.4;
  cfg.max_range_m = 50;
  cfg.fov_min_deg = 270;
  cfg.fov_max_deg = 90;
  const auto cal = load_velodyne_calibration((dir / "VLP32.yaml").string());
  // The reference cloud of SOURCE.txt (nebula's first scan) holds 26216
  // points: so does this decode of it, cut as nebula cuts.
  const auto nebula_cut = reference_vlp32c(pcap, cal, 0.4, 50.0, 27000, 9000, 18000, true);
  REQUIRE(!nebula_cut.empty());
  CHECK(nebula_cut.front().size() == 26216);
  // The recording holds the front half only (270..90 deg), so the packet that
  // crosses the phase jumps from ~90 to ~270 deg inside it: nebula keeps its
  // blocks past 270 deg in the old scan, we (cut per laser at its azimuth)
  // put them in the next. The points are compared with each block in the
  // scan of its own azimuth: 5 scans in the recording.
  const auto ref = reference_vlp32c(pcap, cal, 0.4, 50.0, 27000, 9000, 18000, false);
  REQUIRE(ref.size() >= 4);
  cfg.velodyne_ros_azimuth = true;
  const auto frames = decode_all(cfg);
  REQUIRE(!frames.empty());
  int compared = 0;
  for (const auto& scan : ref) {
    if (scan.size() < 20000) continue;  // a partial scan at either end of the recording
    ++compared;
    const auto [a, b] = best_match(frames, scan);
    std::printf("VLP-32C, ROS azimuths, scan of %zu points: ours in reference %.4f, reference in ours %.4f\n", scan.size(), a, b);
    CHECK(a >= 0.999);
    CHECK(b >= 0.999);
    bool same_count = false;
    for (const auto& f : frames) same_count = same_count || f.points.size() == scan.size();
    CHECK(same_count);
  }
  CHECK(compared >= 3);
  // The manual's firing times move each laser along the azimuth by its firing
  // time's share of the block step (up to 0.625 of it: channels 30 and 31),
  // so the far points of the late-firing (upper) lasers leave the 1 cm radius.
  cfg.velodyne_ros_azimuth = false;
  const auto manual = decode_all(cfg);
  const auto [ma, mb] = best_match(manual, ref[1]);
  std::printf("VLP-32C, manual azimuths, against the same reference: %.4f, %.4f\n", ma, mb);
  CHECK(ma < 0.999);
}
