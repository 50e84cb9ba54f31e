// Hand-made object lists for the traffic tests: movers on known paths,
// sampled at 10 Hz, fed to a TrafficMeasures; what it reports is collected.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/object_list.hpp"
#include "traffic/traffic_measures.hpp"

namespace rt::test {

// 1'700'000'040 s is a multiple of 60 s and of 900 s... of 60 s at least: intervals start at t = 0.
inline constexpr std::int64_t kT0 = 1'700'000'040'000'000'000LL;

struct Pose {
  double x = 0.0, y = 0.0, vx = 0.0, vy = 0.0;
};

struct Mover {
  std::uint32_t id = 1;
  ObjectClass cls = ObjectClass::kCar;
  double length = 4.5, width = 1.8;
  double t_start = 0.0, t_end = 1e9;  // [s] present in the lists
  std::function<Pose(double)> pose;   // at time t [s]
};

// A straight path: at t_start at (x0, y0), velocity (vx, vy).
inline Mover straight(std::uint32_t id, ObjectClass cls, double x0, double y0, double vx, double vy, double t_start, double t_end) {
  Mover m;
  m.id = id;
  m.cls = cls;
  if (cls == ObjectClass::kPedestrian) m.length = m.width = 0.5;
  if (cls == ObjectClass::kTruck) {
    m.length = 10.0;
    m.width = 2.5;
  }
  m.t_start = t_start;
  m.t_end = t_end;
  m.pose = [=](double t) { return Pose{x0 + vx * (t - t_start), y0 + vy * (t - t_start), vx, vy}; };
  return m;
}

// Two straight legs through a corner point: from a to corner, then corner to b, at speed v.
inline Mover turning(std::uint32_t id, double ax, double ay, double cx, double cy, double bx, double by, double v, double t_start) {
  const double l1 = std::hypot(cx - ax, cy - ay), l2 = std::hypot(bx - cx, by - cy);
  Mover m;
  m.id = id;
  m.t_start = t_start;
  m.t_end = t_start + (l1 + l2) / v;
  m.pose = [=](double t) {
    const double d = (t - t_start) * v;
    if (d < l1) {
      const double ux = (cx - ax) / l1, uy = (cy - ay) / l1;
      return Pose{ax + ux * d, ay + uy * d, ux * v, uy * v};
    }
    const double ux = (bx - cx) / l2, uy = (by - cy) / l2;
    return Pose{cx + ux * (d - l1), cy + uy * (d - l1), ux * v, uy * v};
  };
  return m;
}

struct Run {
  std::vector<ZoneStats> stats;  // closed intervals, then the flush
  std::vector<TrafficEvent> events;
  std::vector<double> event_t;  // [s] since kT0
};

inline TrackedObject object_at(const Mover& m, double t) {
  const Pose p = m.pose(t);
  TrackedObject o;
  o.id = m.id;
  o.confirmed = true;
  o.object_class = m.cls;
  o.state = {p.x, p.y, p.vx, p.vy, std::hypot(p.vx, p.vy) > 1e-9 ? std::atan2(p.vy, p.vx) : 0.0, 0.0};
  o.dims = {m.length, m.width, 1.5};
  o.map_x = p.x;
  o.map_y = p.y;
  o.map_yaw = o.state[4];
  return o;
}

// Frames every dt from 0 to t_end [s]; flushes at the end when asked.
inline Run run(TrafficMeasures& tm, const std::vector<Mover>& movers, double t_end, bool flush = true, double dt = 0.1) {
  Run r;
  ObjectList list;
  list.objects.reserve(movers.size());
  const int frames = static_cast<int>(std::llround(t_end / dt));
  for (int k = 0; k <= frames; ++k) {
    const double t = k * dt;
    list.frame_seq = static_cast<std::uint64_t>(k);
    list.sensor_stamp_ns = kT0 + static_cast<std::int64_t>(std::llround(t * 1e9));
    list.objects.clear();
    for (const Mover& m : movers)
      if (t >= m.t_start - 1e-9 && t <= m.t_end + 1e-9) list.objects.push_back(object_at(m, t));
    tm.step(list);
    r.stats.insert(r.stats.end(), tm.stats().begin(), tm.stats().end());
    for (const TrafficEvent& e : tm.events()) {
      r.events.push_back(e);
      r.event_t.push_back(t);
    }
  }
  if (flush) {
    tm.flush();
    r.stats.insert(r.stats.end(), tm.stats().begin(), tm.stats().end());
  }
  return r;
}

inline std::vector<std::array<double, 2>> rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

inline const ZoneStats* find_stats(const Run& r, const char* name, double interval_s = 60.0) {
  const ZoneStats* found = nullptr;
  for (const ZoneStats& s : r.stats)
    if (std::string(s.name) == name && s.interval_s == interval_s) found = &s;
  return found;
}

inline int count_events(const Run& r, EventKind k) {
  int n = 0;
  for (const TrafficEvent& e : r.events) n += e.kind == k ? 1 : 0;
  return n;
}

}  // namespace rt::test
