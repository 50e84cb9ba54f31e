// The per-frame path (preprocess + detect + track) does not allocate once warm:
// a replaced global operator new counts allocations around the steady frames.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "alloc_count.hpp"
#include "core/mounting.hpp"
#include "track/observer_scene.hpp"
#include "preprocess/preprocessor.hpp"
#include "track/tracker.hpp"

TEST_CASE("Preprocess + detect + track allocate nothing per frame once warm", "[track][alloc]") {
  rt::MountingConfig m;
  rt::PreprocessConfig pc_cfg;
  rt::DetectionConfig dc;
  rt::TrackingConfig tc;
  constexpr std::size_t kMax = 60000;
  rt::Preprocessor pre(m, pc_cfg, kMax);
  rt::Tracker tracker(dc, tc, kMax);
  const rt::RigidTransform to_sensor = rt::sensor_to_base(m).inverse();
  std::mt19937 rng(3);
  // Frames of 20 moving cars and 10 pedestrians, precomputed in the sensor frame.
  std::vector<rt::PointCloud> frames(12);
  for (int k = 0; k < 12; ++k) {
    rt::PointCloud base;
    for (int i = 0; i < 20; ++i) {
      rt::test::add_box(base, {6.0 + i * 1.1 + 0.8 * k, (i % 2 == 0 ? -1.0 : 1.0) * (3.0 + (i % 5) * 2.5), 0.0, 4.5, 1.8, 1.5},
                        rng);
    }
    for (int i = 0; i < 10; ++i) rt::test::add_person(base, 8.0 + i * 2.0, 14.0 - 0.15 * k, rng);
    for (std::size_t p = 0; p < base.size(); ++p) {
      const auto s = to_sensor.apply(base.x[p], base.y[p], base.z[p]);
      frames[static_cast<std::size_t>(k)].push_back(static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2]));
    }
  }
  rt::PointCloud objects;
  objects.reserve(kMax);
  rt::ObjectList out;
  rt::PreprocessStats ps;
  rt::TrackerStats ts;
  for (int k = 0; k < 4; ++k) {  // warm up: tracks are born, buffers settle
    pre.process(frames[static_cast<std::size_t>(k)], objects, ps);
    tracker.step(objects, 1'000'000'000LL + k * 100'000'000LL, out, ts);
  }
  const long before = g_allocs.load();
  for (int k = 4; k < 12; ++k) {
    pre.process(frames[static_cast<std::size_t>(k)], objects, ps);
    tracker.step(objects, 1'000'000'000LL + k * 100'000'000LL, out, ts);
  }
  const long after = g_allocs.load();
  CHECK(ts.tracks >= 20);  // a loaded scene (pedestrians touching a car's end may merge into its box)
  CHECK(after - before == 0);
}
