// roadside-bench --traffic: the traffic stage (src/traffic) alone, on a busy
// synthetic site: 20 lanes with a count line each, approaches between
// neighbours, 100 confirmed tracks (cars both ways, pedestrians crossing)
// that leave and are replaced. Prints the cost per frame and the heap
// allocations per frame; figures are printed, never asserted.
#include "traffic_bench.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "traffic/traffic_measures.hpp"

namespace rt::bench {
namespace {

constexpr int kLanes = 20;
constexpr int kTracks = 100;
constexpr double kLaneLength = 120.0;  // [m]

TrafficConfig busy_site() {
  TrafficConfig c;
  c.intervals_s = {60.0, 900.0};
  for (int i = 0; i < kLanes; ++i) {
    const double y0 = -kLanes * 2.0 + 4.0 * i;
    TrafficZone lane;
    lane.name = "lane_" + std::to_string(i);
    lane.kind = TrafficZone::Kind::kLane;
    lane.vertices = {{-kLaneLength / 2, y0}, {kLaneLength / 2, y0}, {kLaneLength / 2, y0 + 3.5}, {-kLaneLength / 2, y0 + 3.5}};
    lane.directed = true;
    lane.heading_deg = i % 2 == 0 ? 0.0 : 180.0;
    c.zones.push_back(lane);
    c.lines.push_back({"line_" + std::to_string(i), {0.0, y0}, {0.0, y0 + 3.5}, lane.heading_deg});
    if (i > 0) c.approaches.push_back({"turn_" + std::to_string(i), "lane_" + std::to_string(i - 1), lane.name});
  }
  return c;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(std::ceil(p / 100.0 * static_cast<double>(v.size()) - 1e-9), 1.0,
                                                     static_cast<double>(v.size()))) -
                 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Track i at frame k: its lane, speed and the id of its current pass.
void place(TrackedObject& o, int i, int k) {
  const int lane = i % kLanes;
  const bool pedestrian = i % 10 == 9;
  const double dir = lane % 2 == 0 ? 1.0 : -1.0;
  const double speed = pedestrian ? 1.4 : 6.0 + 0.12 * i;
  const double t = 0.1 * k;
  const double travel = std::fmod(speed * t + 7.3 * i, kLaneLength);
  const int pass = static_cast<int>((speed * t + 7.3 * i) / kLaneLength);
  o = TrackedObject{};
  o.id = static_cast<std::uint32_t>(1 + i + kTracks * pass);
  o.confirmed = true;
  const double y_lane = -kLanes * 2.0 + 4.0 * lane + 1.75;
  if (pedestrian) {  // crossing the lanes at x = 5 i - 50
    const double y = -kLanes * 2.0 + std::fmod(speed * t + 3.1 * i, 4.0 * kLanes);
    o.state = {5.0 * (i % 20) - 50.0, y, 0.0, speed, M_PI / 2, 0.0};
    o.dims = {0.5, 0.5, 1.7};
    o.object_class = ObjectClass::kPedestrian;
  } else {
    const bool wrong = i == 20;  // one wrong-way driver
    const double d = wrong ? -dir : dir;
    o.state = {d * (travel - kLaneLength / 2), y_lane, d * speed, 0.0, d > 0 ? 0.0 : M_PI, 0.0};
    o.dims = i % 7 == 0 ? std::array<double, 3>{10.0, 2.5, 3.2} : std::array<double, 3>{4.5, 1.8, 1.5};
    o.object_class = i % 7 == 0 ? ObjectClass::kTruck : ObjectClass::kCar;
  }
}

// CPU time of the calling thread [ms]: what the step itself costs, without
// the time the thread waited for a core on a shared machine.
double thread_cpu_ms() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace

int run_traffic_bench(int frames, int warmup) {
  TrafficMeasures tm(busy_site());
  ObjectList list;
  list.objects.resize(kTracks);
  std::vector<double> ms, cpu;
  ms.reserve(static_cast<std::size_t>(frames));
  cpu.reserve(static_cast<std::size_t>(frames));
  std::uint64_t allocs = 0, events = 0, stats = 0;
  const std::int64_t t0 = 1'700'000'000'000'000'000LL;
  for (int k = 0; k < warmup + frames; ++k) {
    list.frame_seq = static_cast<std::uint64_t>(k);
    list.sensor_stamp_ns = t0 + static_cast<std::int64_t>(k) * 100'000'000LL;
    for (int i = 0; i < kTracks; ++i) place(list.objects[static_cast<std::size_t>(i)], i, k);
    const std::uint64_t a0 = thread_allocations();
    const double c0 = thread_cpu_ms();
    const auto s = std::chrono::steady_clock::now();
    tm.step(list);
    const auto e = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_ms();
    const std::uint64_t a1 = thread_allocations();
    if (k < warmup) continue;
    ms.push_back(std::chrono::duration<double, std::milli>(e - s).count());
    cpu.push_back(c1 - c0);
    allocs += a1 - a0;
    events += tm.events().size();
    stats += tm.stats().size();
  }
  double mean = 0.0;
  for (const double v : ms) mean += v;
  mean /= static_cast<double>(std::max<std::size_t>(ms.size(), 1));
  std::printf(
      "roadside-bench --traffic: the traffic stage alone, %d tracks (cars, trucks, pedestrians), %d lanes, %d lines, "
      "%d approaches; %d frames after %d warm-up frames (%.0f s of sensor time)\n",
      kTracks, kLanes, kLanes, kLanes - 1, frames, warmup, 0.1 * frames);
  std::printf("  step, wall time [ms]: p50 %.4f  p99 %.4f  max %.4f  mean %.4f\n", percentile(ms, 50), percentile(ms, 99),
              *std::max_element(ms.begin(), ms.end()), mean);
  std::printf("  step, thread CPU time [ms]: p50 %.4f  p99 %.4f  max %.4f\n", percentile(cpu, 50), percentile(cpu, 99),
              *std::max_element(cpu.begin(), cpu.end()));
  std::printf("  heap allocations per frame: %.3f (%s)\n", static_cast<double>(allocs) / static_cast<double>(frames),
              allocation_hook_active() ? "counted" : "not counted in this build");
  std::printf("  events raised: %llu, statistics closed: %llu\n", static_cast<unsigned long long>(events),
              static_cast<unsigned long long>(stats));
  return 0;
}

}  // namespace rt::bench
