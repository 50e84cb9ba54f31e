// Scenario files: the library parses, errors name the file and key.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "sim/collisions.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace fs = std::filesystem;

TEST_CASE("scenario YAML: errors name the file and the key", "[sim][scenario]") {
  CHECK_THROWS_WITH(rt::sim::parse_scenario("duration_s: 5\nfoo: 1\n", "x.yaml"),
                    Catch::Contains("x.yaml") && Catch::Contains("'foo'"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("actors:\n  - class: bus\n    waypoints: [[0, 0]]\n", "y.yaml"),
                    Catch::Contains("y.yaml") && Catch::Contains("actors[0].class") && Catch::Contains("bus"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("effects: {dropout: lots}\n", "z.yaml"), Catch::Contains("effects.dropout"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("effects: {dropout: 2}\n", "z.yaml"), Catch::Contains("out of range"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("actors:\n  - class: car\n    waypoints: [[0, 0], {x: 1}]\n", "w.yaml"),
                    Catch::Contains("actors[0].waypoints[1]"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("sensor: {preset: hdl64}\n", "s.yaml"), Catch::Contains("sensor.preset"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("seed: [1\n", "bad.yaml"), Catch::Contains("bad.yaml") && Catch::Contains("syntax"));
  CHECK_THROWS_WITH(rt::sim::load_scenario("/nonexistent/s.yaml"), Catch::Contains("/nonexistent/s.yaml"));
  CHECK_THROWS_WITH(rt::sim::parse_scenario("structure: tower\n", "m.yaml"),
                    Catch::Contains("m.yaml") && Catch::Contains("structure") && Catch::Contains("pole, gantry, building"));
  CHECK(rt::sim::parse_scenario("structure: gantry\n", "g.yaml").structure == "gantry");
  CHECK(rt::sim::parse_scenario("duration_s: 5\n", "n.yaml").structure.empty());
}

TEST_CASE("scenario YAML: fields reach the structs", "[sim][scenario]") {
  const auto sc = rt::sim::parse_scenario(R"(
name: t
seed: 7
duration_s: 6
sensor: {preset: os1-128, profile: LEGACY, max_range_m: 25}
mounting: {height: 4.5, pitch_deg: 10, roll_deg: 0}
ground: {slope_x: 0.02}
effects: {range_noise_m: 0.01, dropout: 0.1, rolling_shutter: false, shake: {peak_accel: 2.0, pitch_hz: 1.0}}
static:
  poles: [{x: 5, y: 2}]
  walls: [{from: [0, 10], to: [20, 10], height: 4}]
  trees: [{x: 8, y: -6, crown_radius: 2}]
actors:
  - {id: 5, class: truck, speed: 6, waypoints: [[-20, 0], {x: 40, y: 0, stop_s: 2}]}
  - {class: pedestrian, size: [0.5, 0.5, 1.6], waypoints: [[3, 3]]}
)",
                                          "inline");
  CHECK(sc.seed == 7);
  CHECK(sc.sensor.preset == "os1-128");
  CHECK(sc.sensor.profile == rt::sim::UdpProfile::kLegacy);
  CHECK(sc.mounting.height == 4.5);
  CHECK(sc.ground.slope_x == 0.02);
  CHECK_FALSE(sc.effects.rolling_shutter);
  CHECK(sc.effects.shake.peak_accel == 2.0);
  REQUIRE(sc.walls.size() == 1);
  CHECK(sc.walls[0].x1 == 20);
  REQUIRE(sc.actors.size() == 2);
  CHECK(sc.actors[0].id == 5);
  CHECK(sc.actors[0].l == 10.0);  // the class default
  CHECK(sc.actors[0].waypoints[1].stop_s == 2.0);
  CHECK(sc.actors[1].id == 2);
  CHECK(sc.actors[1].h == 1.6);
}

TEST_CASE("scenario library: every file parses, is short, and renders", "[sim][scenario]") {
  const fs::path dir = fs::path(RT_SOURCE_DIR) / "tests" / "scenarios";
  int n = 0;
  bool dense = false;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path().string());
    const auto sc = rt::sim::load_scenario(e.path().string());
    CHECK(sc.duration_s >= 5.0);
    CHECK(sc.duration_s <= 20.0);
    CHECK_FALSE(sc.actors.empty());
    dense = dense || sc.actors.size() >= 50;
    rt::sim::Simulator sim(sc);
    rt::sim::FrameRender f;
    sim.render(sim.frames_per_run() / 2, f);
    int hits = 0;
    for (const auto& t : f.truth) hits += t.hits;
    CHECK(hits > 0);  // something is in view half-way through
    ++n;
  }
  CHECK(n >= 8);
  CHECK(dense);
}

TEST_CASE("scenario README: the documented example parses", "[sim][scenario]") {
  std::ifstream in(fs::path(RT_SOURCE_DIR) / "tests" / "scenarios" / "README.md");
  REQUIRE(in);
  std::string line, yaml;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("```yaml", 0) == 0) {
      inside = true;
      continue;
    }
    if (inside && line.rfind("```", 0) == 0) break;
    if (inside) yaml += line + "\n";
  }
  const auto sc = rt::sim::parse_scenario(yaml, "README.md");
  CHECK(sc.name == "my_scene");
  REQUIRE(sc.actors.size() == 1);
  CHECK(sc.actors[0].waypoints.size() == 3);
  CHECK(sc.actors[0].waypoints[1].stop_s == 3.0);
  CHECK(sc.effects.shake.peak_accel == 2.0);
  CHECK(sc.start_epoch_ns == 1700000000LL * 1000000000LL);
}

TEST_CASE("scenario YAML: actors that overlap are refused, naming both and when", "[sim][scenario][collisions]") {
  // A car catching up with a truck in its lane: 9 m/s behind 7 m/s, 6 m apart.
  const char* crash = R"(
duration_s: 10
actors:
  - {id: 2, class: car, speed: 9, waypoints: [[45, 1.75], [-10, 1.75]]}
  - {id: 3, class: truck, speed: 7, waypoints: [[38, 1.75], [-15, 1.75]]}
)";
  CHECK_THROWS_WITH(rt::sim::parse_scenario(crash, "crash.yaml"),
                    Catch::Contains("crash.yaml") && Catch::Contains("actors 2 (car) and 3 (truck) overlap"));
  // The gap closes at 2 m/s: 6 m - (2.3 + 5) m of half-lengths is -1.3 m, overlapping from t = 0.
  const auto sc = [] {
    auto s = rt::sim::parse_scenario("duration_s: 10\n", "empty.yaml");
    rt::sim::ActorSpec car, truck;
    car.id = 2;
    car.cls = rt::ObjectClass::kCar;
    car.l = 4.6, car.w = 1.85;
    car.speed = 9;
    car.waypoints = {{60, 1.75}, {-10, 1.75}};
    truck.id = 3;
    truck.cls = rt::ObjectClass::kTruck;
    truck.l = 10.0, truck.w = 2.5;
    truck.speed = 7;
    truck.waypoints = {{40, 1.75}, {-15, 1.75}};
    s.actors = {car, truck};
    return s;
  }();
  // 20 m apart at 2 m/s closing, 7.3 m of half-lengths: contact after 6.35 s.
  const auto c = rt::sim::find_collisions(sc);
  REQUIRE(c.size() == 1);
  CHECK(c[0].a == 2);
  CHECK(c[0].b == 3);
  CHECK(c[0].t_first == Approx(6.4).margin(0.06));  // first 0.05 s sample with > 0.05 m overlap
  CHECK(c[0].depth > 1.0);
  // The same pair in neighbouring lanes (3.5 m apart) never overlaps.
  auto apart = sc;
  apart.actors[1].waypoints = {{40, -1.75}, {-15, -1.75}};
  CHECK(rt::sim::find_collisions(apart).empty());
}

TEST_CASE("the built-in scene: no two actors ever overlap (the library's files are checked on load above)",
          "[sim][scenario][collisions]") {
  const auto sc = rt::sim::default_scenario();
  const auto c = rt::sim::find_collisions(sc);
  for (const auto& x : c) UNSCOPED_INFO(rt::sim::describe(sc, x));
  CHECK(c.empty());
}
