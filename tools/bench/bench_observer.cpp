// Micro-benchmarks of the observer's stages on a synthetic 26k-point frame
// with 50 objects (the benchmark issue's reference load): preprocess, detect
// (cluster + fit), the whole tracker step, and all of it together.
//   bench_observer --benchmark_repetitions=20 --benchmark_report_aggregates_only=true
// reports the median (p50) of the per-frame time.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/mounting.hpp"
#include "detect/detector.hpp"
#include "geo/georeferencer.hpp"
#include "track/observer_scene.hpp"
#include "preprocess/preprocessor.hpp"
#include "track/tracker.hpp"

namespace {

constexpr int kFrames = 20;
constexpr std::size_t kMaxPoints = 65536;

// Frames in the sensor frame: a ground grid inside the 120° FOV and 30 m, plus
// 25 cars and 25 pedestrians.
struct Scene {
  std::vector<rt::PointCloud> frames;
  rt::MountingConfig mounting;
  // `spacing` [m] of the points on the objects' faces: 0.15 is dense (a
  // 128-beam sensor at ~10 m, ~10k object points after the voxel grid), 0.25
  // a typical mix of ranges (~5k); `ground` [m] the ground sampling step.
  Scene(double spacing, double ground) {
    const rt::RigidTransform to_sensor = rt::sensor_to_base(mounting).inverse();
    std::mt19937 rng(1);
    frames.resize(kFrames);
    for (int k = 0; k < kFrames; ++k) {
      rt::PointCloud base;
      for (double r = 3.0; r < 29.0; r += ground) {  // ground returns
        for (double a = -1.0; a <= 1.0; a += 0.16 / r * 11.0 * ground)
          base.push_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), 0.02F);
      }
      const double t = k * 0.1;
      // 25 cars in four lanes, 6.5 m apart, and 25 pedestrians on two sidewalks.
      for (int i = 0; i < 25; ++i) {
        const int lane = i % 4;
        const double dir = lane < 2 ? 1.0 : -1.0;
        const double x = 4.0 + std::fmod((i / 4) * 6.5 + (lane % 2) * 3.0 + dir * 8.0 * t + 52.0, 26.0);
        const double y = lane * 3.5 - 5.25;
        rt::test::add_box(base, {x, y, dir > 0 ? 0.0 : 3.14159, 4.5, 1.8, 1.5}, rng, spacing, 0.02, 1.0);
      }
      for (int i = 0; i < 25; ++i) {
        const double side = i % 2 == 0 ? 9.5 : -9.5;
        rt::test::add_person(base, 6.0 + (i / 2) * 1.6 + 1.2 * t, side + (i % 4 < 2 ? 0.0 : 1.0), rng);
      }
      for (std::size_t p = 0; p < base.size(); ++p) {
        const auto s = to_sensor.apply(base.x[p], base.y[p], base.z[p]);
        frames[static_cast<std::size_t>(k)].push_back(static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2]));
      }
    }
  }
};

const Scene& scene(bool typical = false) {
  static const Scene dense(0.15, 0.2);  // both ~26k points per frame
  static const Scene light(0.25, 0.17);
  return typical ? light : dense;
}

void BM_Preprocess(benchmark::State& state) {
  const Scene& s = scene();
  rt::Preprocessor pre(s.mounting, rt::PreprocessConfig{}, kMaxPoints);
  rt::PointCloud out;
  out.reserve(kMaxPoints);
  rt::PreprocessStats st;
  std::size_t k = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop
    pre.process(s.frames[k++ % kFrames], out, st);
    benchmark::DoNotOptimize(out.x.data());
  }
  state.counters["points_in"] = st.input;
  state.counters["points_out"] = st.after_voxel;
}
BENCHMARK(BM_Preprocess)->Unit(benchmark::kMicrosecond);

// Object clouds after preprocessing, shared by the detect and track benchmarks.
const std::vector<rt::PointCloud>& objects() {
  static const std::vector<rt::PointCloud> o = [] {
    const Scene& s = scene();
    rt::Preprocessor pre(s.mounting, rt::PreprocessConfig{}, kMaxPoints);
    std::vector<rt::PointCloud> v(kFrames);
    rt::PreprocessStats st;
    for (int k = 0; k < kFrames; ++k) {
      v[static_cast<std::size_t>(k)].reserve(kMaxPoints);
      pre.process(s.frames[static_cast<std::size_t>(k)], v[static_cast<std::size_t>(k)], st);
    }
    return v;
  }();
  return o;
}

void BM_Detect(benchmark::State& state) {
  const auto& obj = objects();
  rt::Detector det(rt::DetectionConfig{}, kMaxPoints, 1024);
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  const std::vector<rt::TrackHint> none;
  std::size_t k = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop
    det.detect(obj[k++ % kFrames], none, out, st);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["clusters"] = st.clusters;
}
BENCHMARK(BM_Detect)->Unit(benchmark::kMicrosecond);

void BM_TrackerStep(benchmark::State& state) {
  const auto& obj = objects();
  rt::Tracker tracker(rt::DetectionConfig{}, rt::TrackingConfig{}, kMaxPoints);
  rt::ObjectList out;
  rt::TrackerStats st;
  std::int64_t stamp = 1'000'000'000;
  std::size_t k = 0;
  for (int w = 0; w < 10; ++w) tracker.step(obj[k++ % kFrames], stamp += 100'000'000, out, st);  // warm
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop
    tracker.step(obj[k++ % kFrames], stamp += 100'000'000, out, st);
    benchmark::DoNotOptimize(out.objects.data());
  }
  state.counters["tracks"] = st.tracks;
  state.counters["detections"] = st.detections;
}
BENCHMARK(BM_TrackerStep)->Unit(benchmark::kMicrosecond);

void BM_ObserverFrame(benchmark::State& state) {
  const Scene& s = scene(state.range(0) != 0);
  rt::Preprocessor pre(s.mounting, rt::PreprocessConfig{}, kMaxPoints);
  rt::Tracker tracker(rt::DetectionConfig{}, rt::TrackingConfig{}, kMaxPoints);
  const rt::Georeferencer geo(rt::GeorefConfig{});
  rt::PointCloud obj;
  obj.reserve(kMaxPoints);
  rt::ObjectList out;
  rt::PreprocessStats ps;
  rt::TrackerStats ts;
  std::int64_t stamp = 1'000'000'000;
  std::size_t k = 0;
  for (int w = 0; w < 10; ++w) {
    pre.process(s.frames[k++ % kFrames], obj, ps);
    tracker.step(obj, stamp += 100'000'000, out, ts);
  }
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop
    pre.process(s.frames[k++ % kFrames], obj, ps);
    tracker.step(obj, stamp += 100'000'000, out, ts);
    geo.apply(out);
    benchmark::DoNotOptimize(out.objects.data());
  }
  state.counters["points_in"] = ps.input;
  state.counters["object_points"] = ps.after_voxel;
  state.counters["tracks"] = ts.tracks;
}
BENCHMARK(BM_ObserverFrame)->Arg(0)->Arg(1)->ArgName("typical")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
