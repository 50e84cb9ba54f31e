// The Velodyne (VLP-16, VLP-32C) and Hesai (Pandar64) presets: their packets
// and calibration files read back by the daemon's own decoders. Every decoded
// point is a simulated return of the same laser and firing sequence, its
// range equal to the simulated one (ranges are whole distance units) and its
// position within the format's azimuth unit (0.01 deg); every return of the
// frames the decoder completes is decoded. The ranges carry 0.1 m noise, so a
// point from another firing sequence or frame does not match.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/mounting.hpp"
#include "ingest/hesai_decoder.hpp"
#include "ingest/velodyne_decoder.hpp"
#include "sim/ouster_packets.hpp"
#include "sim/scenario.hpp"
#include "sim/sensor_model.hpp"
#include "sim/simulator.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

rt::sim::Scenario spin_scene(const std::string& preset) {
  rt::sim::Scenario sc;
  sc.seed = 11;
  sc.duration_s = 1.0;
  sc.sensor.preset = preset;
  sc.sensor.window_deg = 360.0;
  sc.mounting = rt::MountingConfig{4.0, 0.0, 8.0, 20.0};
  sc.effects.range_noise_m = 0.1;
  sc.effects.dropout = 0.02;
  // Walls all around, 12-18 m away and 30 m high, a pole and a car: every laser of every sequence hits something.
  sc.walls = {{-12, -15, 18, -15, 30, 0.3}, {18, -15, 18, 14, 30, 0.3}, {18, 14, -12, 14, 30, 0.3}, {-12, 14, -12, -15, 30, 0.3}};
  sc.poles = {{7, 2, 0.15, 6}};
  rt::sim::ActorSpec car;
  car.id = 1;
  car.speed = 8;
  car.waypoints = {{-8, -4, -1, 0}, {14, -4, -1, 0}};
  sc.actors = {car};
  return sc;
}

std::unique_ptr<rt::ScanDecoder> decoder_for(const rt::sim::SensorModel& m) {
  const std::string text = rt::sim::sensor_file_text(m);
  // Frames cut where the simulated turns start (behind the sensor), as tools/accuracy.py replays them.
  rt::SpinOptions cut;
  cut.cut_azimuth_deg = rt::sim::kTurnStartDeg;
  if (m.family == rt::sim::Family::kVelodyne) {
    return std::make_unique<rt::VelodyneDecoder>(rt::velodyne_model_from(m.model),
                                                 rt::parse_velodyne_calibration(text, "<simulated calibration.yaml>"), cut);
  }
  return std::make_unique<rt::HesaiDecoder>(rt::hesai_model_from(m.model),
                                            rt::parse_hesai_calibration(text, "<simulated angle_correction.csv>"), cut);
}

struct Figures {
  std::size_t simulated = 0, decoded = 0, frames = 0;
  double worst_range_mm = 0, worst_xyz_mm = 0, worst_angle_deg = 0;
};

Figures round_trip(const std::string& preset, int frames) {
  const auto sc = spin_scene(preset);
  rt::sim::Simulator sim(sc);
  sim.set_keep_points(true);
  const auto& m = sim.sensor();
  const auto to_sensor = rt::sensor_to_base(sc.mounting).inverse();
  const int n = m.columns_per_frame, px = m.pixels_per_column;
  auto dec = decoder_for(m);
  std::vector<rt::sim::FrameRender> renders(static_cast<std::size_t>(frames));
  std::vector<std::vector<rt::Frame>> decoded_after(static_cast<std::size_t>(frames));
  rt::sim::PacketBatch batch;
  Figures fig;
  std::vector<rt::Frame> out;
  for (int k = 0; k < frames; ++k) {
    sim.render(k, renders[static_cast<std::size_t>(k)]);
    rt::sim::encode_frame_packets(m, renders[static_cast<std::size_t>(k)], batch);
    REQUIRE(batch.packet_size == (m.family == rt::sim::Family::kVelodyne ? 1206U : 1198U));
    for (std::size_t i = 0; i < batch.count(); ++i) {
      REQUIRE_FALSE(dec->feed(batch.packet(i), batch.packet_size, batch.release_ns[i]).has_value());
      rt::Frame f;
      while (dec->pop_frame(f)) out.push_back(std::move(f));
    }
  }
  dec->flush();
  {
    rt::Frame f;
    while (dec->pop_frame(f)) out.push_back(std::move(f));
  }
  // Each simulated return matched at most once: (frame, column, beam) -> used.
  std::vector<char> used(static_cast<std::size_t>(frames * n * px), 0);
  for (const auto& f : out) {
    if (f.completeness < 0.999F) continue;  // the stream's first and last turns
    ++fig.frames;
    for (std::size_t i = 0; i < f.points.size(); ++i) {
      const double x = f.points.x[i], y = f.points.y[i], z = f.points.z[i];
      const int beam = f.points.ring[i];
      REQUIRE(beam < px);
      const double r = std::sqrt(x * x + y * y + z * z);
      // The firing sequence from the point's azimuth (clockwise from +x).
      double a = std::atan2(-y, x) * 180.0 / kPi;
      a -= rt::sim::spin_azimuth_deg(m, 0, beam);  // the laser's offset at column 0
      const int col = static_cast<int>(std::lround(a * n / 360.0 + 2.0 * n)) % n;
      int best_k = -1;
      double best = 1e9;
      for (int k = 0; k < frames; ++k) {
        const auto& rf = renders[static_cast<std::size_t>(k)];
        const auto pix = static_cast<std::size_t>(col * px + beam);
        if (rf.range_mm[pix] == 0 || used[static_cast<std::size_t>(k * n * px) + pix] != 0) continue;
        const double d = std::abs(rf.range_mm[pix] - r * 1000.0);
        if (d < best) {
          best = d;
          best_k = k;
        }
      }
      INFO(preset << " ring " << beam << " column " << col << " range " << r);
      REQUIRE(best_k >= 0);
      const auto& rf = renders[static_cast<std::size_t>(best_k)];
      const auto pix = static_cast<std::size_t>(col * px + beam);
      used[static_cast<std::size_t>(best_k * n * px) + pix] = 1;
      ++fig.decoded;
      fig.worst_range_mm = std::max(fig.worst_range_mm, best);
      const auto s = to_sensor.apply(rf.point_base[pix * 3], rf.point_base[pix * 3 + 1], rf.point_base[pix * 3 + 2]);
      const double e = std::sqrt((s[0] - x) * (s[0] - x) + (s[1] - y) * (s[1] - y) + (s[2] - z) * (s[2] - z));
      fig.worst_xyz_mm = std::max(fig.worst_xyz_mm, e * 1000.0);
      fig.worst_angle_deg = std::max(fig.worst_angle_deg, e / r * 180.0 / kPi);
    }
  }
  for (const auto& rf : renders)
    for (const auto v : rf.range_mm) fig.simulated += v != 0 ? 1U : 0U;
  return fig;
}

}  // namespace

TEST_CASE("spinning presets: lasers, elevations, timing and packets per frame", "[sim][sensor]") {
  rt::sim::SensorSpec spec;
  spec.window_deg = 360.0;
  for (const auto& [preset, beams, lo, hi, packets, size] :
       {std::tuple{"vlp-16", 16, -15.0, 15.0, 75, 1206}, std::tuple{"vlp-32c", 32, -25.0, 15.0, 150, 1206},
        std::tuple{"pandar64", 64, -24.879, 14.9, 300, 1198}}) {
    INFO(preset);
    spec.preset = preset;
    CHECK(rt::sim::is_spinning_preset(preset));
    const auto m = rt::sim::make_sensor_model(spec);
    CHECK(m.pixels_per_column == beams);
    CHECK(*std::min_element(m.altitude_deg.begin(), m.altitude_deg.end()) == Approx(lo));
    CHECK(*std::max_element(m.altitude_deg.begin(), m.altitude_deg.end()) == Approx(hi));
    CHECK(m.window_first == 0);
    CHECK(m.window_last == 1799);
    CHECK(m.columns_per_frame / m.columns_per_packet == packets);
    CHECK(rt::sim::ouster_packet_size(m) == static_cast<std::size_t>(size));
    CHECK(m.frame_rate_hz == Approx(10.0).epsilon(0.005));
  }
  spec.preset = "vlp-16";
  const auto v16 = rt::sim::make_sensor_model(spec);
  CHECK(v16.frame_period_ns() == 1800LL * 55296);  // 1800 sequences of 55.296 us: 0.2 deg each
  CHECK(v16.altitude_deg[1] == 1.0);
  CHECK(v16.altitude_deg[14] == -1.0);
  CHECK(v16.fire_ns[15] == 15 * 2304);
  spec.preset = "vlp-32c";
  const auto v32 = rt::sim::make_sensor_model(spec);
  CHECK(v32.fire_ns[30] == 15 * 2304);  // fired in pairs
  CHECK(v32.azimuth_deg[1] == 4.2);
  CHECK(rt::sim::sensor_file_name(v32) == "calibration.yaml");
  spec.preset = "pandar64";
  CHECK(rt::sim::sensor_file_name(rt::sim::make_sensor_model(spec)) == "angle_correction.csv");
  spec.window_deg = 120.0;
  CHECK_THROWS_WITH(rt::sim::make_sensor_model(spec), Catch::Contains("window_deg 360 only"));
}

TEST_CASE("spinning presets: the daemon's Velodyne and Hesai decoders read back every simulated return", "[sim][packets]") {
  for (const auto& [preset, unit_mm] : {std::pair{"vlp-16", 2.0}, std::pair{"vlp-32c", 4.0}, std::pair{"pandar64", 4.0}}) {
    INFO(preset);
    const Figures f = round_trip(preset, 5);
    std::printf(
        "round trip %-8s: %zu complete frames, %zu points decoded of %zu simulated, worst range %.3f mm, "
        "position %.2f mm, angle %.4f deg\n",
        preset, f.frames, f.decoded, f.simulated, f.worst_range_mm, f.worst_xyz_mm, f.worst_angle_deg);
    CHECK(f.frames >= 3);
    // Complete frames hold all but the returns of the first and last turns.
    CHECK(f.decoded * 50 >= f.simulated * (10 * f.frames - 1));  // of 5 frames rendered
    CHECK(f.decoded <= f.simulated);
    CHECK(f.worst_range_mm <= 0.05 * unit_mm);  // whole units: float rounding only
    CHECK(f.worst_angle_deg <= 0.01);           // the packets' azimuth unit
  }
}

TEST_CASE("spinning presets: scenario files name them, and a wrong key names the key and what it expects", "[sim][scenario]") {
  const auto sc = rt::sim::parse_scenario("sensor: {preset: vlp-32c}\n", "vlp.yaml");
  CHECK(sc.sensor.window_deg == 360.0);
  CHECK(rt::sim::make_sensor_model(sc.sensor).model == "VLP32C");
  CHECK(rt::sim::parse_scenario("sensor: {preset: pandar64, window_deg: 360, frame_rate_hz: 10}\n", "p.yaml").sensor.preset ==
        "pandar64");
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: vlp-16, window_deg: 120}\n", "a.yaml"),
                    Catch::Contains("key 'sensor.window_deg'") && Catch::Contains("expected 360"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: vlp-16, columns: 1024}\n", "b.yaml"),
                    Catch::Contains("key 'sensor.columns'"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: pandar64, frame_rate_hz: 20}\n", "c.yaml"),
                    Catch::Contains("key 'sensor.frame_rate_hz'") && Catch::Contains("expected 10"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: vlp-64}\n", "d.yaml"),
                    Catch::Contains("key 'sensor.preset'") && Catch::Contains("vlp-16, vlp-32c, pandar64"));
}
