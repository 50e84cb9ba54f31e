// The learned static background on frames ray-cast by the simulator: static
// structure becomes background while traffic passes, road users stay
// foreground, a parked vehicle becomes background after park_s, and the
// saved model is used from the first frame after a restart unless the
// mounting changed.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "preprocess/background_model.hpp"
#include "preprocess/preprocessor.hpp"
#include "sim/simulator.hpp"

namespace {

rt::sim::Scenario street(double duration_s) {
  rt::sim::Scenario sc;
  sc.seed = 7;
  sc.duration_s = duration_s;
  sc.sensor.preset = "os1-64";
  sc.sensor.window_deg = 360.0;
  sc.sensor.columns = 1024;
  sc.effects.range_noise_m = 0.02;
  sc.effects.dropout = 0.01;
  sc.poles = {{9, 3, 0.15, 5}, {-6, -7, 0.12, 6}};
  sc.walls = {{-12, 10, 12, 10, 2.5, 0.3}};
  sc.trees = {{14, -6, 0.15, 2.5, 1.8, 0.3, 0.5, 0.3}};
  // Traffic the whole time: a car each way every few seconds.
  int id = 1;
  for (double t = 0.0; t < duration_s; t += 3.0) {
    rt::sim::ActorSpec car;
    car.id = id++;
    car.cls = rt::ObjectClass::kCar;
    car.start_s = t;
    car.speed = 9;
    car.waypoints = {{-25, -1.5, -1, 0}, {25, -1.5, -1, 0}};
    sc.actors.push_back(car);
    rt::sim::ActorSpec back = car;
    back.id = id++;
    back.start_s = t + 1.5;
    back.waypoints = {{25, 1.8, -1, 0}, {-25, 1.8, -1, 0}};
    sc.actors.push_back(back);
  }
  return sc;
}

// The frame's returns in the sensor frame (beam = ring), and what each hit.
struct SensorFrame {
  rt::PointCloud cloud;
  std::vector<std::int32_t> hit;
  std::vector<double> height;  // above the ground [m]
  std::int64_t stamp_ns = 0;
};

void to_sensor(const rt::sim::Simulator& sim, const rt::sim::FrameRender& f, SensorFrame& out) {
  const rt::RigidTransform inv = rt::sensor_to_base(sim.scenario().mounting).inverse();
  const std::size_t px = static_cast<std::size_t>(sim.sensor().pixels_per_column);
  out.cloud.clear();
  out.hit.clear();
  out.height.clear();
  out.stamp_ns = f.stamp_ns;
  for (std::size_t i = 0; i < f.range_mm.size(); ++i) {
    if (f.range_mm[i] == 0) continue;
    const double* b = &f.point_base[i * 3];
    const auto s = inv.apply(b[0], b[1], b[2]);
    out.cloud.push_back(static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2]), 0.0F,
                        static_cast<std::uint16_t>(i % px));
    out.hit.push_back(f.hit[i]);
    out.height.push_back(b[2]);
  }
}

struct Counts {
  std::size_t static_n = 0, static_bg = 0, actor_n = 0, actor_fg = 0;
  double static_share() const { return static_n ? static_cast<double>(static_bg) / static_cast<double>(static_n) : 0.0; }
  double actor_share() const { return actor_n ? static_cast<double>(actor_fg) / static_cast<double>(actor_n) : 0.0; }
};

// Classifies (and learns from) every return above 0.3 m within 30 m.
Counts classify(rt::BackgroundModel& m, const SensorFrame& f) {
  Counts c;
  m.begin_frame(f.stamp_ns);
  for (std::size_t i = 0; i < f.cloud.size(); ++i) {
    const float x = f.cloud.x[i], y = f.cloud.y[i], z = f.cloud.z[i];
    const float r = std::sqrt(x * x + y * y + z * z);
    if (r > 30.0F) continue;
    if (f.height[i] <= 0.3) {  // the ground: learned from, not classified (as in the preprocessor)
      m.learn(x, y, r, f.cloud.ring[i]);
      continue;
    }
    const bool bg = m.classify(x, y, r, f.cloud.ring[i]);
    if (f.hit[i] == rt::sim::kHitStatic) {
      ++c.static_n;
      c.static_bg += bg ? 1U : 0U;
    } else if (f.hit[i] >= 0) {
      ++c.actor_n;
      c.actor_fg += bg ? 0U : 1U;
    }
  }
  m.end_frame();
  return c;
}

std::string temp_dir() {
  std::string t = (std::filesystem::temp_directory_path() / "rt-background-XXXXXX").string();
  REQUIRE(mkdtemp(t.data()) != nullptr);
  return t;
}

}  // namespace

TEST_CASE("background: static structure is learned while traffic passes, the traffic stays foreground", "[background]") {
  rt::sim::Scenario sc = street(40.0);
  rt::sim::Simulator sim(sc);
  sim.set_keep_points(true);
  rt::BackgroundConfig bc;
  bc.enabled = true;
  bc.state_dir.clear();
  rt::BackgroundModel model;
  model.configure(bc, sc.mounting);
  rt::sim::FrameRender fr;
  SensorFrame f;
  Counts early, late;
  for (std::int64_t k = 0; k < 400; ++k) {
    sim.render(k, fr);
    to_sensor(sim, fr, f);
    const Counts c = classify(model, f);
    Counts& acc = k < 20 ? early : (k >= 300 ? late : early);
    if (k >= 20 && k < 300) continue;
    acc.static_n += c.static_n;
    acc.static_bg += c.static_bg;
    acc.actor_n += c.actor_n;
    acc.actor_fg += c.actor_fg;
  }
  INFO("first 2 s: static " << early.static_share() << ", after 30 s: static " << late.static_share() << " actors "
                            << late.actor_share() << " of " << late.actor_n);
  CHECK(early.static_share() < 0.05);  // nothing is background before it was learned
  REQUIRE(late.static_n > 10000);
  REQUIRE(late.actor_n > 5000);
  CHECK(late.static_share() >= 0.99);
  CHECK(late.actor_share() >= 0.95);
  const rt::BackgroundStatus st = model.status();
  CHECK(st.state == rt::BackgroundState::kReady);
  CHECK(st.age_s == Approx(39.9).margin(0.2));
  CHECK(st.memory_bytes == model.cells() * (24 + 8));
}

TEST_CASE("background: a vehicle parked longer than park_s becomes background", "[background]") {
  rt::sim::Scenario sc = street(2.0);
  sc.actors.clear();
  sc.duration_s = 60.0;
  rt::sim::ActorSpec car;
  car.id = 1;
  car.cls = rt::ObjectClass::kCar;
  car.start_s = 10.0;  // the road is learned before it comes
  car.speed = 6;
  car.waypoints = {{-25, -1.5, -1, 0}, {8, -1.5, -1, 30}, {25, -1.5, -1, 0}};  // stops 30 s at x = 8
  sc.actors = {car};
  rt::sim::Simulator sim(sc);
  sim.set_keep_points(true);
  rt::BackgroundConfig bc;
  bc.enabled = true;
  bc.learn_s = 4.0;
  bc.park_s = 10.0;
  rt::BackgroundModel model;
  model.configure(bc, sc.mounting);
  rt::sim::FrameRender fr;
  SensorFrame f;
  // The car reaches x = 8 after about 6-7 s (from t = 10 s), stands until about t = 47 s.
  Counts stopped_early, stopped_late;
  for (std::int64_t k = 0; k < 460; ++k) {
    sim.render(k, fr);
    to_sensor(sim, fr, f);
    const Counts c = classify(model, f);
    Counts* acc = k >= 190 && k < 240 ? &stopped_early : (k >= 350 && k < 450 ? &stopped_late : nullptr);
    if (acc == nullptr) continue;
    acc->actor_n += c.actor_n;
    acc->actor_fg += c.actor_fg;
  }
  INFO("parked 2-7 s: foreground " << stopped_early.actor_share() << "; parked 18-28 s: " << stopped_late.actor_share());
  REQUIRE(stopped_early.actor_n > 1000);
  REQUIRE(stopped_late.actor_n > 1000);
  CHECK(stopped_early.actor_share() >= 0.9);  // not yet: parked for less than park_s
  CHECK(stopped_late.actor_share() <= 0.1);   // parked for longer: background
}

TEST_CASE("background: a saved model is used from the first frame, a moved sensor invalidates it", "[background]") {
  rt::sim::Scenario sc = street(40.0);
  rt::sim::Simulator sim(sc);
  sim.set_keep_points(true);
  const std::string dir = temp_dir();
  rt::PreprocessConfig pc;
  pc.fov_deg = 360.0;
  pc.background.enabled = true;
  pc.background.state_dir = dir;
  rt::sim::FrameRender fr;
  SensorFrame f;
  rt::PointCloud out;
  out.reserve(200000);
  rt::PreprocessStats st;
  {
    rt::Preprocessor pre(sc.mounting, pc, 200000);
    for (std::int64_t k = 0; k < 300; ++k) {
      sim.render(k, fr);
      to_sensor(sim, fr, f);
      pre.process(f.cloud, out, st, f.stamp_ns);
    }
    CHECK(pre.background().status().state == rt::BackgroundState::kReady);
    std::string error;
    REQUIRE(pre.background().save(dir, error));
    CHECK(error.empty());
  }
  sim.render(300, fr);
  to_sensor(sim, fr, f);

  SECTION("restart, same mounting: the first frame already removes the background") {
    rt::Preprocessor pre(sc.mounting, pc, 200000);
    std::string message;
    REQUIRE(pre.background().load(dir, message));
    CHECK(message.empty());
    pre.process(f.cloud, out, st, f.stamp_ns);
    INFO("first frame: " << st.after_static << " returns above the ground, " << st.after_background << " foreground");
    CHECK(pre.background().status().state == rt::BackgroundState::kReady);
    CHECK(pre.background().status().share > 0.5);
    CHECK(st.after_background < st.after_static / 2);
    // The same frame by the model restarted without its file: nothing removed.
    rt::PreprocessConfig fresh = pc;
    fresh.background.state_dir.clear();
    rt::Preprocessor cold(sc.mounting, fresh, 200000);
    rt::PreprocessStats cst;
    cold.process(f.cloud, out, cst, f.stamp_ns);
    CHECK(cst.after_background == cst.after_static);
    CHECK(cold.background().status().state == rt::BackgroundState::kLearning);
  }
  SECTION("restart, the sensor moved: the model is discarded with a message") {
    rt::MountingConfig moved = sc.mounting;
    moved.pitch_deg += 2.0;
    rt::Preprocessor pre(moved, pc, 200000);
    std::string message;
    CHECK_FALSE(pre.background().load(dir, message));
    INFO(message);
    CHECK(message.find("mounting changed") != std::string::npos);
    CHECK(pre.background().learned_cells() == 0);
    pre.process(f.cloud, out, st, f.stamp_ns);
    CHECK(st.after_background == st.after_static);
    CHECK(pre.background().status().state == rt::BackgroundState::kLearning);
  }
  SECTION("another cell layout: discarded") {
    rt::PreprocessConfig other = pc;
    other.background.azimuth_cells = 1024;
    rt::Preprocessor pre(sc.mounting, other, 200000);
    std::string message;
    CHECK_FALSE(pre.background().load(dir, message));
    CHECK(message.find("azimuth cells") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}
