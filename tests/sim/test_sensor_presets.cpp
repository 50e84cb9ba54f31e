// The Ouster presets (32, 64 and 128 beams; 45 or 90 deg vertical; a 120 deg
// window or the full 360 deg at 512, 1024 or 2048 columns): their tables, the
// scenario keys that choose them, and the daemon's own Ouster decoder reading
// the packets and metadata back (points, beams, window).
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "ingest/ouster_decoder.hpp"
#include "ingest/ouster_metadata.hpp"
#include "sim/ouster_packets.hpp"
#include "sim/scenario.hpp"
#include "sim/sensor_model.hpp"
#include "sim/simulator.hpp"

namespace {

rt::sim::Scenario preset_scene(const std::string& preset, double window_deg, int columns, double rate_hz) {
  rt::sim::Scenario sc;
  sc.seed = 7;
  sc.duration_s = 1.0;
  sc.sensor.preset = preset;
  sc.sensor.window_deg = window_deg;
  sc.sensor.columns = columns;
  sc.sensor.frame_rate_hz = rate_hz;
  sc.mounting = rt::MountingConfig{5.0, 0.0, 10.0, 0.0};
  // Walls all around, 12 m away and 30 m high: every beam of every column has something to hit.
  sc.walls = {{-12, -12, 12, -12, 30, 0.3}, {12, -12, 12, 12, 30, 0.3}, {12, 12, -12, 12, 30, 0.3}, {-12, 12, -12, -12, 30, 0.3}};
  return sc;
}

}  // namespace

TEST_CASE("Ouster presets: beams, vertical field of view, columns and windows", "[sim][sensor]") {
  rt::sim::SensorSpec spec;
  for (const auto& [preset, beams, fov] :
       {std::tuple{"os1-32", 32, 45.0}, std::tuple{"os1-64", 64, 45.0}, std::tuple{"os1-128", 128, 45.0},
        std::tuple{"os0-32", 32, 90.0}, std::tuple{"os0-64", 64, 90.0}, std::tuple{"os0-128", 128, 90.0}}) {
    INFO(preset);
    spec.preset = preset;
    spec.window_deg = 120.0;
    spec.columns = 0;
    const auto m = rt::sim::make_sensor_model(spec);
    CHECK(m.pixels_per_column == beams);
    CHECK(m.altitude_deg.size() == static_cast<std::size_t>(beams));
    CHECK(m.altitude_deg.front() == Approx(fov / 2));
    CHECK(m.altitude_deg.back() == Approx(-fov / 2));
    CHECK(m.columns_per_frame == 1024);
    CHECK(m.window_columns() == 342);  // 120 deg of 1024
    spec.window_deg = 360.0;
    spec.columns = 2048;
    const auto full = rt::sim::make_sensor_model(spec);
    CHECK(full.window_first == 0);
    CHECK(full.window_last == 2047);
    CHECK(full.lidar_mode == "2048x10");
  }
  spec.preset = "os1-64";
  spec.window_deg = 120.0;
  spec.frame_rate_hz = 20.0;
  spec.columns = 0;
  CHECK(rt::sim::make_sensor_model(spec).columns_per_frame == 512);
  spec.columns = 2048;  // Ouster has no 2048x20 mode
  CHECK_THROWS_WITH(rt::sim::make_sensor_model(spec), Catch::Contains("10 Hz"));
  spec.frame_rate_hz = 10.0;
  spec.columns = 1000;
  CHECK_THROWS_WITH(rt::sim::make_sensor_model(spec), Catch::Contains("512, 1024 or 2048"));
  spec.preset = "e1r";
  spec.columns = 0;
  spec.window_deg = 360.0;  // a directional sensor
  CHECK_THROWS_WITH(rt::sim::make_sensor_model(spec), Catch::Contains("e1r"));
}

TEST_CASE("scenario YAML: sensor window_deg and columns", "[sim][scenario][sensor]") {
  const auto sc = rt::sim::parse_scenario("sensor: {preset: os1-32, window_deg: 360, columns: 2048}\n", "a.yaml");
  CHECK(sc.sensor.preset == "os1-32");
  CHECK(sc.sensor.window_deg == 360.0);
  CHECK(sc.sensor.columns == 2048);
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: os1-32, window_deg: 180}\n", "b.yaml"),
                    Catch::Contains("b.yaml") && Catch::Contains("sensor.window_deg"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: os1-32, columns: 768}\n", "c.yaml"),
                    Catch::Contains("sensor.columns"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: os1-32, columns: 2048, frame_rate_hz: 20}\n", "d.yaml"),
                    Catch::Contains("d.yaml") && Catch::Contains("key 'sensor'") && Catch::Contains("10 Hz"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: e1r, window_deg: 360}\n", "e.yaml"),
                    Catch::Contains("e.yaml") && Catch::Contains("e1r"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: os2-128}\n", "f.yaml"),
                    Catch::Contains("sensor.preset") && Catch::Contains("os0-64"));
}

TEST_CASE("Ouster presets: the daemon's decoder reads the capture back (points, beams, window)", "[sim][sensor][packets]") {
  struct Case {
    const char* preset;
    double window_deg;
    int columns;
    double rate_hz;
    int beams, expect_columns;
  };
  for (const auto& c : {Case{"os1-32", 120.0, 0, 10.0, 32, 1024}, Case{"os1-64", 360.0, 1024, 10.0, 64, 1024},
                        Case{"os1-128", 360.0, 2048, 10.0, 128, 2048}, Case{"os0-64", 120.0, 512, 20.0, 64, 512},
                        Case{"os1-32", 360.0, 512, 20.0, 32, 512}}) {
    INFO(c.preset << " " << c.window_deg << " deg, " << c.expect_columns << " columns, " << c.rate_hz << " Hz");
    rt::sim::Simulator sim(preset_scene(c.preset, c.window_deg, c.columns, c.rate_hz));
    const auto md = rt::parse_ouster_metadata(rt::sim::metadata_json(sim.sensor()), "sim");
    CHECK(md.pixels_per_column == c.beams);
    CHECK(md.columns_per_frame == c.expect_columns);
    CHECK(md.window_columns() == (c.window_deg == 360.0 ? c.expect_columns : sim.sensor().window_columns()));
    rt::OusterDecoder decoder(md);
    rt::sim::FrameRender f;
    rt::sim::PacketBatch batch;
    rt::Frame out;
    for (std::int64_t k = 0; k < 3; ++k) {
      sim.render(k, f);
      rt::sim::encode_frame_packets(sim.sensor(), f, batch);
      for (std::size_t i = 0; i < batch.count(); ++i) {
        REQUIRE_FALSE(decoder.feed(batch.packet(i), batch.packet_size, batch.release_ns[i]).has_value());
      }
      decoder.flush();
      REQUIRE(decoder.pop_frame(out));
      std::size_t returns = 0;
      for (const auto r : f.range_mm) returns += r != 0 ? 1U : 0U;
      CHECK(out.completeness == 1.0F);
      CHECK(out.points.size() == returns);
      CHECK(returns > static_cast<std::size_t>(sim.sensor().pixels_per_frame() * 9 / 10));  // the walls and the ground
      std::set<int> rings;
      double az_max = 0.0;
      bool ahead = false, behind = false, left = false, right = false;
      for (std::size_t i = 0; i < out.points.size(); ++i) {
        rings.insert(out.points.ring[i]);
        const double az = std::atan2(out.points.y[i], out.points.x[i]) * 180.0 / M_PI;
        az_max = std::max(az_max, std::abs(az));
        ahead = ahead || std::abs(az) < 30.0;
        behind = behind || std::abs(az) > 150.0;
        left = left || (az > 60.0 && az < 120.0);
        right = right || (az < -60.0 && az > -120.0);
      }
      CHECK(rings.size() == static_cast<std::size_t>(c.beams));
      CHECK(*rings.rbegin() == c.beams - 1);
      CHECK(ahead);
      if (c.window_deg == 360.0) {
        CHECK(behind);
        CHECK(left);
        CHECK(right);
      } else {
        // 60 deg either side of +x, and the beams' azimuth offsets (at most 4.2 deg).
        CHECK(az_max < 60.0 + 4.2 + 0.5);
        CHECK(az_max > 55.0);
      }
    }
    CHECK(decoder.packets_lost() == 0);
  }
}
