// Levelling on the real captures of ../shared/data (read in place; skipped
// with a message when absent). No truth is shipped with them; what is
// asserted is what the folders' SOURCE.txt says of the scenes: the nebula
// VLS-128 is roof-mounted on a vehicle with the ground at z ~ -2.1 m, the
// ouster-sdk OS-1-128 drive is outdoor; the velocity.report capture is one
// packet, too little to show a ground.
#include <catch2/catch.hpp>
#include <cmath>

#include "calibrate/level_source.hpp"
#include "ingest/frame_source_factory.hpp"
#include "test_support.hpp"

using rt::calibrate::GroundFitOptions;
using rt::calibrate::LevelResult;

namespace {

LevelResult level(const rt::SourceConfig& src, const GroundFitOptions& o = {}) {
  auto source = rt::make_frame_source(src);
  return rt::calibrate::level_source(*source, o, {});
}

rt::SourceConfig capture(rt::SensorFamily family, const std::filesystem::path& pcap, const std::filesystem::path& metadata,
                         int port) {
  rt::SourceConfig src;
  src.type = rt::SourceType::kPcap;
  src.family = family;
  src.pcap = pcap.string();
  src.metadata = metadata.string();
  src.port = port;
  src.replay_speed = 0;
  return src;
}

void check_levelled(const LevelResult& r) {
  REQUIRE(r.ok);
  CHECK(r.ground_rms_m < 0.1);
  int enough = 0;
  for (const auto& s : r.sectors) enough += s.enough;
  CHECK(enough >= 4);  // the residual is reported across the view
  CHECK(r.ground_r90_m > 8.0);
  CHECK(r.warnings.empty());
}

}  // namespace

TEST_CASE("calibrate data: nebula VLS-128 on a vehicle roof, ground about 2.1 m below", "[calibrate][data]") {
  const auto dir = rt::test::shared_data() / "nebula/velodyne_vls128";
  RT_REQUIRE_DATA(dir);
  auto src = capture(rt::SensorFamily::kVelodyne, dir / "DERIVED_velodyne_vls128_from_bag.pcap", dir / "VLS128.yaml", 2368);
  src.velodyne_model = "VLS128";
  src.min_range_m = 0.3;
  src.max_range_m = 300;
  const auto r = level(src);
  check_levelled(r);
  INFO("height " << r.mounting.height << " roll " << r.mounting.roll_deg << " pitch " << r.mounting.pitch_deg);
  CHECK(r.mounting.height > 1.8);
  CHECK(r.mounting.height < 2.4);
  CHECK(std::abs(r.mounting.roll_deg) < 3.0);  // upright on a roof
  CHECK(std::abs(r.mounting.pitch_deg) < 3.0);
  CHECK(r.frames_fitted == r.frames);
  // With the roll hint of an upright sensor: the same plane.
  GroundFitOptions o;
  o.roll_hint_deg = 0.0;
  const auto h = level(src, o);
  REQUIRE(h.ok);
  CHECK(std::abs(h.mounting.height - r.mounting.height) < 0.01);
}

TEST_CASE("calibrate data: ouster-sdk OS-1-128 outdoor drive levels upright", "[calibrate][data]") {
  const auto root = rt::test::shared_data() / "ouster-sdk";
  RT_REQUIRE_DATA(root);
  const auto src =
      capture(rt::SensorFamily::kOuster, root / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap", root / "OS-1-128_v2.3.0_1024x10.json", 7502);
  const auto r = level(src);
  check_levelled(r);
  INFO("height " << r.mounting.height << " roll " << r.mounting.roll_deg << " pitch " << r.mounting.pitch_deg);
  CHECK(r.mounting.height > 1.0);
  CHECK(r.mounting.height < 3.0);
  CHECK(std::abs(r.mounting.roll_deg) < 5.0);
  CHECK(std::abs(r.mounting.pitch_deg) < 5.0);
  CHECK(r.frames_fitted == 3);
}

TEST_CASE("calibrate data: one Pandar40P packet shows no ground, and says why", "[calibrate][data]") {
  const auto dir = rt::test::shared_data() / "velocity-report-hesai40p";
  RT_REQUIRE_DATA(dir);
  auto src = capture(rt::SensorFamily::kHesai, dir / "sample_packet.pcapng", dir / "Pandar40P_Angle Correction File.csv", 2369);
  src.hesai_model = "Pandar40P";
  const auto r = level(src);
  CHECK(!r.ok);
  CHECK(r.reason.find("no ground plane") != std::string::npos);
}
