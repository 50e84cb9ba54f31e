#include "bench_scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "core/mounting.hpp"
#include "ingest/ouster_decoder.hpp"
#include "ingest/ouster_metadata.hpp"
#include "sim/ouster_packets.hpp"
#include "sim/sensor_model.hpp"
#include "sim/simulator.hpp"

namespace rt::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kReach = 27.0;    // [m] ground distance kept clear of the 30 m range limit
constexpr double kFacadeX = 25.0;  // [m] building facade across the view
constexpr double kFacadeY = 17.0;  // [m] facades along both sides
constexpr double kFacadeH = 20.0;  // [m] tall enough that the upward beams (+25 deg) hit it
constexpr double kFreeX = 23.0;    // [m] actors stay in front of the facades
constexpr double kFreeY = 15.0;
constexpr double kHalfAngle = 55.0;  // [deg] inside the 60 deg half field of view
constexpr double kLaneGap = 3.5;     // [m] between the two lanes of a vehicle loop
constexpr double kFrameRate = 10.0;  // [Hz]

// Half width of the usable area at distance x [m].
double half_width(double x) {
  return std::min({x * std::tan(kHalfAngle * kPi / 180.0), std::sqrt(std::max(0.0, kReach * kReach - x * x)), kFreeY});
}

struct Rect {
  double x0, y0, x1, y1;
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

sim::ActorSpec base_actor(int id, ObjectClass c) {
  sim::ActorSpec a;
  a.id = id;
  a.cls = c;
  const auto s = sim::default_size(c);
  a.l = s[0];
  a.w = s[1];
  a.h = s[2];
  return a;
}

// A closed loop through `corners`, entered at arc length s0, for `laps` laps.
std::vector<sim::Waypoint> loop_path(const std::vector<std::array<double, 2>>& corners, double s0, int laps) {
  const std::size_t n = corners.size();
  if (n < 2) throw std::invalid_argument("loop_path: a loop needs two corners or more");
  std::vector<double> len(n);
  double perim = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = corners[i];
    const auto& b = corners[(i + 1) % n];
    len[i] = std::hypot(b[0] - a[0], b[1] - a[1]);
    perim += len[i];
  }
  s0 = std::fmod(s0, perim);
  std::size_t seg = 0;
  while (s0 > len[seg]) {
    s0 -= len[seg];
    seg = (seg + 1) % n;
  }
  const auto& a = corners[seg];
  const auto& b = corners[(seg + 1) % n];
  const double f = len[seg] > 0 ? s0 / len[seg] : 0.0;
  std::vector<sim::Waypoint> w;
  w.push_back({a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), -1.0, 0.0});
  for (int lap = 0; lap < laps; ++lap) {
    for (std::size_t k = 1; k <= n; ++k) {
      const auto& c = corners[(seg + k) % n];
      w.push_back({c[0], c[1], -1.0, 0.0});
    }
  }
  return w;
}

double loop_length(const std::vector<std::array<double, 2>>& c) {
  double p = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    p += std::hypot(c[(i + 1) % c.size()][0] - c[i][0], c[(i + 1) % c.size()][1] - c[i][1]);
  return p;
}

// Places the actors: vehicles and cyclists on two-lane loops across the field
// of view, pedestrians walking small loops in the cells between them.
void place_actors(const ScenarioDef& def, double duration_s, sim::Scenario& sc) {
  std::vector<Rect> keep_out;
  if (def.bus_beside_pole) {
    sim::ActorSpec bus = base_actor(9000, ObjectClass::kTruck);
    bus.l = 12.0;
    bus.w = 2.55;
    bus.h = 3.2;
    bus.waypoints = {{6.5, -2.0, -1.0, 0.0}};
    bus.yaw_deg = 0.0;
    sc.actors.push_back(bus);
    keep_out.push_back({-1.0, -4.8, 14.0, 0.8});
  }
  if (def.actors <= 0) return;
  std::mt19937_64 rng(def.seed * 7919U + 17U);
  const int n_vehicles =
      def.actors <= 50 ? static_cast<int>(std::lround(0.3 * def.actors)) : static_cast<int>(std::lround(0.1 * def.actors));
  int id = 1;
  int placed_vehicles = 0;
  std::vector<Rect> vehicle_bands;
  // One two-lane vehicle loop across the far part of the view; the near part
  // is left to pedestrians (a crosswalk and a plaza).
  {
    const double a = kFreeX - 5.5;
    const double y = half_width(a + kLaneGap) - 3.0;
    std::vector<std::array<double, 2>> corners{{a, -y}, {a, y}, {a + kLaneGap, y}, {a + kLaneGap, -y}};
    vehicle_bands.push_back({a - 1.6, -100, a + kLaneGap + 1.6, 100});
    const double perim = loop_length(corners);
    const int here = std::min(static_cast<int>(perim / 8.5), n_vehicles);
    for (int k = 0; k < here; ++k, ++placed_vehicles) {
      const int v = placed_vehicles;
      ObjectClass c = ObjectClass::kCar;
      if (v % 6 == 5) c = ObjectClass::kTruck;
      else if (v % 4 == 1) c = ObjectClass::kCyclist;
      else if (v % 7 == 3) c = ObjectClass::kMotorcycle;
      sim::ActorSpec act = base_actor(id++, c);
      if (c == ObjectClass::kTruck) act.l = std::min(act.l, 6.5);  // fits the loop's spacing
      act.speed = c == ObjectClass::kCyclist ? 4.0 : 6.0;
      act.turn_radius = 1.6;
      act.lateral_accel = 3.0;
      const int laps = static_cast<int>(std::ceil(duration_s * act.speed / perim)) + 2;
      act.waypoints = loop_path(corners, perim * k / here, laps);
      sc.actors.push_back(act);
    }
  }
  // Pedestrian cells.
  std::vector<std::array<double, 2>> cells;
  for (double x = 5.0; x <= kFreeX - 1.0; x += 1.8) {
    const double yw = half_width(x) - 1.0;
    for (double y = -yw; y <= yw; y += 1.6) {
      bool ok = true;
      for (const Rect& r : vehicle_bands) ok = ok && !r.contains(x, y);
      for (const Rect& r : keep_out) ok = ok && !r.contains(x, y);
      if (ok) cells.push_back({x, y});
    }
  }
  std::shuffle(cells.begin(), cells.end(), rng);
  const int n_peds = def.actors - placed_vehicles;
  std::uniform_real_distribution<double> speed(0.9, 1.5);
  int placed_peds = 0;
  for (std::size_t cell = 0; cell < cells.size() && placed_peds < n_peds; ++cell) {
    const double cx = cells[cell][0], cy = cells[cell][1];
    const bool pair = def.touching_pedestrians && placed_peds + 1 < n_peds && cell % 2 == 0;
    const double v = speed(rng);
    for (int member = 0; member < (pair ? 2 : 1); ++member, ++placed_peds) {
      // Shoulder to shoulder when walking along y: 0.6 m between centres.
      const double ox = member * 0.6;
      std::vector<std::array<double, 2>> corners{
          {cx - 0.55 + ox, cy - 0.3}, {cx - 0.55 + ox, cy + 0.3}, {cx - 0.05 + ox, cy + 0.3}, {cx - 0.05 + ox, cy - 0.3}};
      sim::ActorSpec p = base_actor(id++, ObjectClass::kPedestrian);
      p.speed = v;
      p.accel = 0.8;
      p.decel = 1.0;
      p.turn_radius = 0.2;
      p.lateral_accel = 1.5;
      const double perim = loop_length(corners);
      p.waypoints = loop_path(corners, 0.0, static_cast<int>(std::ceil(duration_s * v / perim)) + 2);
      sc.actors.push_back(p);
    }
  }
}

std::vector<sim::WallSpec> facades() {
  return {{kFacadeX, -kFacadeY, kFacadeX, kFacadeY, kFacadeH, 0.4},
          {4.0, -kFacadeY, kFacadeX, -kFacadeY, kFacadeH, 0.4},
          {4.0, kFacadeY, kFacadeX, kFacadeY, kFacadeH, 0.4}};
}

}  // namespace

std::vector<CropBox> static_crop_boxes() {
  std::vector<CropBox> boxes;
  for (const sim::WallSpec& w : facades()) {
    constexpr double kMargin = 0.5;  // [m] beyond the wall's half thickness (range noise, ray grazing)
    CropBox b;
    b.min = {std::min(w.x0, w.x1) - w.thickness / 2 - kMargin, std::min(w.y0, w.y1) - w.thickness / 2 - kMargin, -1.0};
    b.max = {std::max(w.x0, w.x1) + w.thickness / 2 + kMargin, std::max(w.y0, w.y1) + w.thickness / 2 + kMargin, w.height + 1.0};
    boxes.push_back(b);
  }
  return boxes;
}

std::vector<ScenarioDef> standard_scenarios() {
  return {
      {"S0", "26k points, no objects: the fixed overhead", 1, 0, false, false, 0.0, 1},
      {"S1", "26k points, 10 objects: the paper's node (E1R class)", 1, 10, false, false, 0.0, 2},
      {"S2", "26k points, 50 objects, touching pedestrians included", 1, 50, true, false, 0.0, 3},
      {"S3", "about 80k points, 30 objects (RoboSense M1 class)", 3, 30, false, false, 0.0, 4},
      {"S4", "about 150k points, 50 objects (Hesai AT128 class)", 6, 50, true, false, 0.0, 5},
      {"S5", "300k points, 100 objects, a bus beside the pole (one huge cluster)", 12, 100, true, true, 0.0, 6},
      {"S6", "rain or blockage: 70 % of the returns scattered along their rays, 10 objects", 1, 10, false, false, 0.7, 7},
  };
}

std::vector<ScenarioDef> points_sweep() {
  std::vector<ScenarioDef> v;
  for (const int k : {1, 2, 3, 6, 9, 12}) {
    v.push_back({"P" + std::to_string(k), std::to_string(k) + " sub-sensors, 20 objects", k, 20, false, false, 0.0, 11});
  }
  return v;
}

std::vector<ScenarioDef> objects_sweep() {
  std::vector<ScenarioDef> v;
  for (const int n : {10, 25, 50, 100, 150, 200}) {
    v.push_back({"O" + std::to_string(n), "one sensor, " + std::to_string(n) + " objects", 1, n, true, false, 0.0, 12});
  }
  return v;
}

sim::Scenario make_scenario(const ScenarioDef& def, int sub_sensor) {
  sim::Scenario sc;
  sc.name = def.name;
  sc.source = "<roadside-bench>";
  sc.seed = def.seed * 100 + static_cast<std::uint64_t>(sub_sensor);
  sc.duration_s = 3600.0;
  sc.sensor.preset = "e1r";
  sc.sensor.frame_rate_hz = kFrameRate;
  sc.mounting = MountingConfig{};  // the paper's node
  // Sub-sensor k is turned by k / n of the E1R column spacing (360 / 624 deg).
  sc.mounting.yaw_deg = 360.0 / 624.0 * sub_sensor / def.sub_sensors;
  sc.walls = facades();
  place_actors(def, 120.0, sc);
  return sc;
}

FrameStore generate_frames(const ScenarioDef& def, std::size_t count) {
  FrameStore store;
  const int subs = std::max(1, def.sub_sensors);
  const RigidTransform base_to_s0 = sensor_to_base(make_scenario(def, 0).mounting).inverse();
  std::vector<PointCloud> merged(count);
  std::vector<Frame> primary(count);
  for (int k = 0; k < subs; ++k) {
    const sim::Scenario sc = make_scenario(def, k);
    sim::Simulator simulator(sc);
    const RigidTransform tf = sensor_to_base(sc.mounting);
    OusterDecoder decoder(parse_ouster_metadata(sim::metadata_json(simulator.sensor()), "<simulator>"));
    store.period_ns = simulator.sensor().frame_period_ns();
    sim::FrameRender render;
    sim::PacketBatch batch;
    std::size_t got = 0;
    Frame f;
    auto take = [&]() {
      while (got < count && decoder.pop_frame(f)) {
        PointCloud& out = merged[got];
        out.reserve(out.size() + f.points.size());
        for (std::size_t i = 0; i < f.points.size(); ++i) {
          // Sub-sensor frame -> base -> sensor frame of sub-sensor 0.
          const auto b = tf.apply(f.points.x[i], f.points.y[i], f.points.z[i]);
          const auto s = base_to_s0.apply(b[0], b[1], b[2]);
          out.push_back(static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2]), f.points.intensity[i],
                        f.points.ring[i], f.points.t_offset_ns[i]);
        }
        if (k == 0) {
          primary[got].stamp_ns = f.stamp_ns;
          primary[got].sensor_frame_id = f.sensor_frame_id;
          primary[got].time_source = f.time_source;
          primary[got].completeness = f.completeness;
        }
        ++got;
      }
    };
    // One frame of lead-in so the decoder's first frame is complete.
    for (std::int64_t frame = 0; got < count && frame < static_cast<std::int64_t>(count) + 4; ++frame) {
      simulator.render(frame, render);
      if (k == 0 && frame < static_cast<std::int64_t>(count)) {
        store.actors_active += static_cast<double>(render.truth.size()) / static_cast<double>(count);
        for (const sim::ActorTruth& t : render.truth) {
          if (t.hits >= 10) store.actors_seen += 1.0 / static_cast<double>(count);
        }
      }
      sim::encode_frame_packets(simulator.sensor(), render, batch);
      for (std::size_t p = 0; p < batch.count(); ++p) {
        ++store.packets;
        if (decoder.feed(batch.packet(p), batch.packet_size, batch.release_ns[p]).has_value()) ++store.packets_refused;
        take();
      }
    }
    decoder.flush();
    take();
    if (got < count) throw std::runtime_error("decoder produced fewer frames than rendered for " + def.name);
  }
  std::mt19937_64 rng(def.seed * 31U + 5U);
  std::uniform_real_distribution<float> u01(0.0F, 1.0F);
  std::uniform_real_distribution<float> along(0.08F, 0.9F);
  store.frames.resize(count);
  double sum = 0;
  for (std::size_t i = 0; i < count; ++i) {
    Frame& fr = store.frames[i];
    fr = primary[i];
    fr.points = std::move(merged[i]);
    if (def.scatter_fraction > 0.0) {
      // Rain / blockage: a return from a drop or spray in front of the true
      // surface, at a random fraction of its range (the simulator has no such effect).
      for (std::size_t p = 0; p < fr.points.size(); ++p) {
        if (u01(rng) >= def.scatter_fraction) continue;
        const float a = along(rng);
        fr.points.x[p] *= a;
        fr.points.y[p] *= a;
        fr.points.z[p] *= a;
      }
    }
    store.max_points = std::max(store.max_points, fr.points.size());
    sum += static_cast<double>(fr.points.size());
    store.bytes += fr.points.capacity() * (4 * sizeof(float) + sizeof(std::uint16_t) + sizeof(std::uint32_t));
  }
  store.mean_points = count > 0 ? sum / static_cast<double>(count) : 0.0;
  return store;
}

}  // namespace rt::bench
