// A vehicle parked from the first frame becomes background after learn_s;
// the tracker holds its track with the background's returns in its box
// (tracking.background_hold, the measurement model's background_held case)
// until it drives off, when the detection takes the track again. With the
// hold off (the control) the track is lost once the car is background.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <unistd.h>

#include "core/mounting.hpp"
#include "preprocess/preprocessor.hpp"
#include "sim/sensor_model.hpp"
#include "sim/simulator.hpp"
#include "track/held_tracks.hpp"
#include "track/tracker.hpp"

namespace {

constexpr double kParkX = 8.0, kParkY = -4.0;
constexpr double kLeaveS = 24.0;  // the car stands this long from the first frame, then drives off

rt::sim::Scenario parked_scene() {
  rt::sim::Scenario sc;
  sc.seed = 11;
  sc.duration_s = 40.0;
  sc.sensor.preset = "os1-64";
  sc.sensor.window_deg = 360.0;
  sc.sensor.columns = 1024;
  sc.effects.range_noise_m = 0.02;
  sc.effects.dropout = 0.01;
  sc.poles = {{9, 3, 0.15, 5}};
  sc.walls = {{-12, 12, 12, 12, 2.5, 0.3}};
  rt::sim::ActorSpec car;
  car.id = 1;
  car.cls = rt::ObjectClass::kCar;
  car.speed = 6.0;
  car.waypoints = {
      {kParkX - 0.3, kParkY, -1, 0}, {kParkX, kParkY, -1, kLeaveS}, {28, kParkY, -1, 0}};  // stands from the first frame
  sc.actors = {car};
  return sc;
}

// The frame's returns in the sensor frame, beam = ring (as the decoders give them).
void to_sensor(const rt::sim::Simulator& sim, const rt::sim::FrameRender& f, rt::PointCloud& out) {
  const rt::RigidTransform inv = rt::sensor_to_base(sim.scenario().mounting).inverse();
  const std::size_t px = static_cast<std::size_t>(sim.sensor().pixels_per_column);
  out.clear();
  for (std::size_t i = 0; i < f.range_mm.size(); ++i) {
    if (f.range_mm[i] == 0) continue;
    const double* b = &f.point_base[i * 3];
    const auto s = inv.apply(b[0], b[1], b[2]);
    out.push_back(static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2]), 0.0F,
                  static_cast<std::uint16_t>(i % px));
  }
}

// The same as the decoder computes it from the ranges (the pole's shake is in
// these; the base-frame truth of to_sensor has none).
void measured(const rt::sim::Simulator& sim, const rt::sim::FrameRender& f, rt::PointCloud& out) {
  const rt::sim::SensorModel& m = sim.sensor();
  const std::size_t px = static_cast<std::size_t>(m.pixels_per_column);
  out.clear();
  for (std::size_t i = 0; i < f.range_mm.size(); ++i) {
    if (f.range_mm[i] == 0) continue;
    const int col = m.window_first + static_cast<int>(i / px), beam = static_cast<int>(i % px);
    const auto s = rt::sim::ouster_xyz_sensor(m, col, beam, f.range_mm[i]);
    out.push_back(static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2]), 0.0F,
                  static_cast<std::uint16_t>(beam));
  }
}

struct Run {
  int frames_parked = 0;                    // frames 10 s .. kLeaveS: the car is background
  int parked_tracked = 0;                   // of those: a published track within 1.5 m of the car
  std::map<std::uint32_t, int> parked_ids;  // ids of those tracks
  int frames_leaving = 0;                   // frames kLeaveS + 3 .. + 5 s: the car drives off
  int leaving_tracked = 0;
  std::map<std::uint32_t, int> leaving_ids;
  std::uint64_t held = 0;  // background_held cases
  std::vector<rt::Tracker::HeldTrack> held_at_end_of_parking;
};

const rt::TrackedObject* near(const rt::ObjectList& list, double x, double y) {
  for (const rt::TrackedObject& o : list.objects) {
    if (std::hypot(o.state[0] - x, o.state[1] - y) <= 1.5) return &o;
  }
  return nullptr;
}

// `state_dir`: the model is loaded from there; `save_dir`: saved there at the end.
Run run(bool hold, double seconds, const std::vector<rt::Tracker::HeldTrack>* restore = nullptr,
        const std::string& state_dir = "", const std::string& save_dir = "") {
  rt::sim::Scenario sc = parked_scene();
  rt::sim::Simulator sim(sc);
  sim.set_keep_points(true);
  rt::PreprocessConfig pc;
  pc.fov_deg = 360.0;
  pc.background.enabled = true;
  pc.background.learn_s = 4.0;
  pc.background.state_dir = state_dir;
  rt::Preprocessor pre(sc.mounting, pc, 200000);
  if (!state_dir.empty()) {
    std::string message;
    REQUIRE(pre.background().load(state_dir, message));
  }
  rt::TrackingConfig tc;
  tc.background_hold = hold;
  rt::Tracker tracker(rt::DetectionConfig{}, tc);
  if (restore != nullptr) tracker.restore_held(*restore);
  rt::PointCloud cloud, objects, background;
  cloud.reserve(200000);
  objects.reserve(200000);
  background.reserve(100000);
  rt::sim::FrameRender fr;
  rt::PreprocessStats ps;
  rt::TrackerStats ts;
  rt::ObjectList list;
  Run r;
  const std::int64_t frames = static_cast<std::int64_t>(seconds * 10.0);
  for (std::int64_t k = 0; k < frames; ++k) {
    sim.render(k, fr);
    to_sensor(sim, fr, cloud);
    pre.process(cloud, objects, ps, fr.stamp_ns, &background);
    tracker.set_background(&background);
    tracker.step(objects, fr.stamp_ns, list, ts);
    r.held += ts.cases[static_cast<std::size_t>(rt::MeasurementCase::kBackgroundHeld)];
    const double t = static_cast<double>(k) * 0.1;
    const rt::sim::ActorTruth* car = fr.truth.empty() ? nullptr : &fr.truth.front();
    if (car == nullptr) continue;
    if ((restore != nullptr || t >= 10.0) && t < kLeaveS - 0.5) {
      ++r.frames_parked;
      if (const rt::TrackedObject* o = near(list, car->x, car->y)) {
        ++r.parked_tracked;
        ++r.parked_ids[o->id];
      }
      tracker.held_tracks(r.held_at_end_of_parking);
    } else if (t >= kLeaveS + 3.0 && t < kLeaveS + 5.0 && car->hits >= 20) {
      ++r.frames_leaving;
      if (const rt::TrackedObject* o = near(list, car->x, car->y)) {
        ++r.leaving_tracked;
        ++r.leaving_ids[o->id];
      }
    }
  }
  if (!save_dir.empty()) {
    std::string error;
    REQUIRE(pre.background().save(save_dir, error));
  }
  return r;
}

std::string temp_dir() {
  std::string t = (std::filesystem::temp_directory_path() / "rt-held-XXXXXX").string();
  REQUIRE(mkdtemp(t.data()) != nullptr);
  return t;
}

}  // namespace

TEST_CASE("background hold: a car parked from the first frame keeps its track after it became background", "[background][hold]") {
  const Run held = run(true, kLeaveS + 5.0);
  const Run lost = run(false, kLeaveS + 5.0);
  INFO("hold on: tracked in " << held.parked_tracked << " of " << held.frames_parked << " parked frames, "
                              << held.parked_ids.size() << " ids, " << held.held << " held; leaving: " << held.leaving_tracked
                              << " of " << held.frames_leaving << "; hold off: tracked in " << lost.parked_tracked << " of "
                              << lost.frames_parked);
  REQUIRE(held.frames_parked >= 130);
  // With the hold: one track the whole time it stands (it is background from about 4-8 s on).
  CHECK(held.parked_tracked == held.frames_parked);
  CHECK(held.parked_ids.size() == 1);
  CHECK(held.held >= 100);
  // The control: without the hold the background takes the car and its track.
  CHECK(lost.held == 0);
  CHECK(lost.parked_tracked <= lost.frames_parked / 10);
  // Driving off: its returns are foreground again and the held track takes them.
  REQUIRE(held.frames_leaving >= 10);
  CHECK(held.leaving_tracked >= held.frames_leaving - 2);
  REQUIRE(!held.leaving_ids.empty());
  CHECK(held.leaving_ids.begin()->first == held.parked_ids.begin()->first);
}

TEST_CASE("background hold: held tracks saved with the model are restored after a restart", "[background][hold]") {
  const std::string dir = temp_dir();
  // The first run learns (the car is background after learn_s) and holds the car.
  rt::sim::Scenario sc = parked_scene();
  const Run first = run(true, 15.0, nullptr, "", dir);
  {
    std::string error;
    REQUIRE(first.held_at_end_of_parking.size() == 1);
    CHECK(std::hypot(first.held_at_end_of_parking[0].x - kParkX, first.held_at_end_of_parking[0].y - kParkY) < 0.5);
    REQUIRE(rt::save_held_tracks(dir, sc.mounting, first.held_at_end_of_parking, error));
  }
  std::vector<rt::Tracker::HeldTrack> loaded;
  std::string message;
  REQUIRE(rt::load_held_tracks(dir, sc.mounting, loaded, message));
  REQUIRE(loaded.size() == 1);
  CHECK(loaded[0].x == Approx(first.held_at_end_of_parking[0].x).margin(1e-3));
  // Another mounting: discarded.
  rt::MountingConfig moved = sc.mounting;
  moved.pitch_deg += 1.0;
  std::vector<rt::Tracker::HeldTrack> none;
  CHECK_FALSE(rt::load_held_tracks(dir, moved, none, message));
  CHECK(message.find("mounting changed") != std::string::npos);
  CHECK(none.empty());
  // Restarted from the saved model, the car is background from the first
  // frame: with the restored track it is tracked from the first frame, without it never.
  const Run restored = run(true, 20.0, &loaded, dir);
  const Run fresh = run(true, 20.0, nullptr, dir);
  INFO("restored: tracked in " << restored.parked_tracked << " of " << restored.frames_parked
                               << "; without: " << fresh.parked_tracked << " of " << fresh.frames_parked);
  REQUIRE(restored.frames_parked >= 190);
  CHECK(restored.parked_tracked == restored.frames_parked);
  CHECK(fresh.parked_tracked <= 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("background: the pole's shake is estimated from the ground", "[background][shake]") {
  // 2 m/s^2 at the head: the simulator sways the pole about its foot by
  // A sin(w t) in pitch (about the base y axis) and roll (about x), A = a / (h w^2).
  rt::sim::Scenario sc = parked_scene();
  sc.actors.clear();
  sc.effects.shake.peak_accel = 2.0;
  rt::sim::Simulator sim(sc);
  sim.set_keep_points(true);
  const double h = sc.mounting.height, kPi = 3.14159265358979323846;
  const double wp = 2 * kPi * sc.effects.shake.pitch_hz, wr = 2 * kPi * sc.effects.shake.roll_hz;
  const double amp_p = 2.0 / (h * wp * wp), amp_r = 2.0 / (h * wr * wr);
  rt::PreprocessConfig pc;
  pc.fov_deg = 360.0;
  pc.background.enabled = true;
  rt::Preprocessor pre(sc.mounting, pc, 200000);
  rt::PointCloud cloud, objects;
  cloud.reserve(200000);
  objects.reserve(200000);
  rt::sim::FrameRender fr;
  rt::PreprocessStats ps;
  double err2 = 0.0, truth2 = 0.0;
  int n = 0;
  for (std::int64_t k = 0; k < 300; ++k) {
    sim.render(k, fr);
    measured(sim, fr, cloud);
    pre.process(cloud, objects, ps, fr.stamp_ns);
    if (k < 150) continue;                                  // the long-term mean has settled
    const double tg = static_cast<double>(k) * 0.1 + 0.05;  // the middle of the sweep
    const double dp = amp_p * std::sin(wp * tg), dr = amp_r * std::sin(wr * tg + 1.0);
    err2 += std::pow(pre.tilt()[0] - dr, 2) + std::pow(pre.tilt()[1] - dp, 2);
    truth2 += dr * dr + dp * dp;
    ++n;
  }
  const double rms_err = std::sqrt(err2 / n), rms_truth = std::sqrt(truth2 / n);
  INFO("tilt rms " << rms_truth * 180.0 / kPi << " deg, estimate's error rms " << rms_err * 180.0 / kPi << " deg");
  CHECK(rms_truth > 0.002);          // the shake is there (0.2 deg)
  CHECK(rms_err < 0.3 * rms_truth);  // and the ground tells it
}
