#include "eval/traffic_eval.hpp"
#include "eval/traffic_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace rt::eval {
namespace {

std::int64_t to_ns(double stamp_s) { return static_cast<std::int64_t>(std::llround(stamp_s * 1e9)); }

// One interval over the whole recording (a day, aligned to the clock: a
// recording across midnight UTC gives two, merged below).
TrafficConfig single_interval(const TrafficConfig& config) {
  TrafficConfig c = config;
  c.intervals_s = {86400.0};
  return c;
}

// Two samples of the same zone (the recording crossed the interval's boundary) as one.
void merge_into(ZoneStats& a, const ZoneStats& b) {
  const double fa = a.frames, fb = b.frames, f = std::max(fa + fb, 1.0);
  a.queue_mean_m = (a.queue_mean_m * fa + b.queue_mean_m * fb) / f;
  a.queue_mean_vehicles = (a.queue_mean_vehicles * fa + b.queue_mean_vehicles * fb) / f;
  a.queue_max_m = std::max(a.queue_max_m, b.queue_max_m);
  a.queue_max_vehicles = std::max(a.queue_max_vehicles, b.queue_max_vehicles);
  a.frames += b.frames;
  a.occupied_frames += b.occupied_frames;
  a.occupancy = a.frames > 0 ? static_cast<double>(a.occupied_frames) / a.frames : 0.0;
  const double ha = a.headways, hb = b.headways, h = std::max(ha + hb, 1.0);
  a.headway_mean_s = (a.headway_mean_s * ha + b.headway_mean_s * hb) / h;
  a.gap_mean_s = (a.gap_mean_s * ha + b.gap_mean_s * hb) / h;
  if (b.headways > 0) {
    a.headway_min_s = a.headways > 0 ? std::min(a.headway_min_s, b.headway_min_s) : b.headway_min_s;
    a.gap_min_s = a.headways > 0 ? std::min(a.gap_min_s, b.gap_min_s) : b.gap_min_s;
  }
  a.headways += b.headways;
  for (std::size_t c = 0; c < static_cast<std::size_t>(kNumClasses); ++c) {
    const double na = a.speed_samples[c], nb = b.speed_samples[c], n = std::max(na + nb, 1.0);
    a.mean_speed[c] = (a.mean_speed[c] * na + b.mean_speed[c] * nb) / n;
    if (nb > na) a.p85_speed[c] = b.p85_speed[c];  // the larger sample's (a percentile does not merge)
    a.speed_samples[c] += b.speed_samples[c];
    a.count[c] += b.count[c];
    a.count_against[c] += b.count_against[c];
  }
  a.end_ns = b.end_ns;
}

void collect(TrafficMeasures& tm, TrafficRun& run) {
  for (const ZoneStats& s : tm.stats()) {
    auto it = std::find_if(run.stats.begin(), run.stats.end(), [&](const NamedStats& n) { return n.name == s.name; });
    if (it == run.stats.end()) run.stats.push_back({s.name, s});
    else merge_into(it->stats, s);
  }
  for (const TrafficEvent& e : tm.events()) run.events.push_back({e.zone_name, e});
}

template <class Frames, class Fill> TrafficRun run_stage(const TrafficConfig& config, const Frames& frames, Fill fill) {
  TrafficRun run;
  TrafficMeasures tm(single_interval(config));
  ObjectList list;
  for (const auto& f : frames) {
    list.frame_seq = static_cast<std::uint64_t>(f.frame);
    list.sensor_stamp_ns = to_ns(f.stamp);
    list.objects.clear();
    fill(f, list);
    tm.step(list);
    collect(tm, run);
  }
  tm.flush();
  collect(tm, run);
  return run;
}

TrackedObject tracked(std::int64_t id, ObjectClass cls, double x, double y, double vx, double vy, double yaw, double l, double w,
                      double h) {
  TrackedObject o;
  o.id = static_cast<std::uint32_t>(id);
  o.confirmed = true;
  o.object_class = cls;
  o.state = {x, y, vx, vy, yaw, 0.0};
  o.dims = {l, w, h};
  o.map_x = x;
  o.map_y = y;
  o.map_yaw = yaw;
  return o;
}

std::string parties(const TrafficEvent& e) {
  std::string s = class_name(e.a.object_class);
  if (e.has_b) s += std::string("+") + class_name(e.b.object_class);
  return s;
}

bool is_vehicle(const std::string& cls) { return cls == "car" || cls == "truck" || cls == "motorcycle"; }

}  // namespace

TrafficRun traffic_of_truth(const TrafficConfig& config, const std::vector<TruthFrame>& truth) {
  // The exact boxes need no persistence: a time to collision below the
  // threshold in one frame is a near miss.
  TrafficConfig exact = config;
  exact.ttc_min_frames = 1;
  return run_stage(exact, truth, [](const TruthFrame& f, ObjectList& list) {
    for (const TruthObject& o : f.objects)  // ids from 1 (0 marks a free PET cell)
      list.objects.push_back(tracked(o.id + 1, o.cls, o.x, o.y, o.vx, o.vy, o.yaw, o.l, o.w, o.h));
  });
}

TrafficRun traffic_of_tracks(const TrafficConfig& config, const std::vector<TrackFrame>& tracks, const EvalOptions& opt) {
  return run_stage(config, tracks, [&](const TrackFrame& f, ObjectList& list) {
    for (const TrackObject& o : f.objects)
      if (confirmed(o, opt)) list.objects.push_back(tracked(o.id + 1, o.cls, o.x, o.y, o.vx, o.vy, o.yaw, o.l, o.w, o.h));
  });
}

TrafficTimeline traffic_timeline(const TrafficConfig& config, const std::vector<TrackFrame>& tracks, const EvalOptions& opt) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  TrafficTimeline tl;
  const TrafficConfig c = single_interval(config);
  for (const CountLine& l : c.lines) tl.zones.push_back({l.name, "line", {l.from, l.to}, l.heading_deg * kDeg, true});
  for (const TrafficZone& z : c.zones) {
    static const char* const kinds[] = {"lane", "stop_area", "crosswalk", "carriageway"};
    tl.zones.push_back({z.name, kinds[static_cast<int>(z.kind)], z.vertices, z.heading_deg * kDeg,
                        z.directed || z.kind == TrafficZone::Kind::kStopArea});
  }
  for (const Approach& a : c.approaches) tl.zones.push_back({a.name, "approach", {}, 0.0, false});
  TrafficMeasures tm(c);
  ObjectList list;
  std::vector<ZoneStats> last;  // the open interval's, or the one just closed
  char b[160];
  for (const TrackFrame& f : tracks) {
    list.frame_seq = static_cast<std::uint64_t>(f.frame);
    list.sensor_stamp_ns = to_ns(f.stamp);
    list.objects.clear();
    for (const TrackObject& o : f.objects)
      if (confirmed(o, opt)) list.objects.push_back(tracked(o.id + 1, o.cls, o.x, o.y, o.vx, o.vy, o.yaw, o.l, o.w, o.h));
    tm.step(list);
    for (const TrafficEvent& e : tm.events()) {
      const bool timed = e.kind == EventKind::kPet || e.kind == EventKind::kTtc;
      std::snprintf(b, sizeof b, "%s %.2f %s", event_name(e.kind), e.value,
                    timed                            ? "s"
                    : e.kind == EventKind::kWrongWay ? "m/s"
                                                     : "s on it");
      tl.events.push_back({f.stamp, event_name(e.kind), e.x, e.y, b});
    }
    const auto& open = tm.open_stats(0);
    if (!open.empty()) last = open;
    std::vector<std::string> labels;
    for (const ZoneStats& s : last) {
      unsigned n = 0, against = 0;
      for (std::size_t k = 0; k < static_cast<std::size_t>(kNumClasses); ++k) {
        n += s.count[k];
        against += s.count_against[k];
      }
      if (s.kind == StatsKind::kLine) {
        std::snprintf(b, sizeof b, "%s: %u (%u against)", s.name, n, against);
      } else if (s.kind == StatsKind::kZone) {
        const double occ = s.frames > 0 ? 100.0 * s.occupied_frames / s.frames : 0.0;
        const int w = std::snprintf(b, sizeof b, "%s: %u in, occupied %.0f %%", s.name, n, occ);
        if (s.queue_max_vehicles > 0 && w > 0 && static_cast<std::size_t>(w) < sizeof b)
          std::snprintf(b + w, sizeof b - static_cast<std::size_t>(w), ", queue up to %u (%.1f m)", s.queue_max_vehicles,
                        s.queue_max_m);
      } else {
        std::snprintf(b, sizeof b, "%s: %u", s.name, n);
      }
      labels.emplace_back(b);
    }
    tl.labels.push_back(std::move(labels));
  }
  return tl;
}

TrafficScore score_traffic(const TrafficRun& truth, const TrafficRun& measured) {
  TrafficScore s;
  auto add = [&](const std::string& zone, const char* kind, const char* measure, const std::string& cls, double t, double m,
                 double tol) {
    TrafficRow r{zone, kind, measure, cls, t, m, tol, true};
    if (tol >= 0.0) {
      r.ok = std::abs(m - t) <= tol + 1e-9;
      ++s.checked;
      s.met += r.ok ? 1 : 0;
    }
    s.rows.push_back(std::move(r));
  };
  const ZoneStats none{};
  for (const NamedStats& ts : truth.stats) {
    auto it = std::find_if(measured.stats.begin(), measured.stats.end(), [&](const NamedStats& n) { return n.name == ts.name; });
    const ZoneStats& t = ts.stats;
    const ZoneStats& m = it != measured.stats.end() ? it->stats : none;
    const char* kind = stats_kind_name(t.kind);
    for (std::size_t c = 0; c < static_cast<std::size_t>(kNumClasses); ++c) {
      const std::string cls = class_name(static_cast<ObjectClass>(c));
      const auto count_tol = [&](double v) { return is_vehicle(cls) ? 0.0 : std::floor(v / 50.0); };
      if (t.count[c] > 0 || m.count[c] > 0) add(ts.name, kind, "count", cls, t.count[c], m.count[c], count_tol(t.count[c]));
      if (t.kind == StatsKind::kLine && (t.count_against[c] > 0 || m.count_against[c] > 0))
        add(ts.name, kind, "count_against", cls, t.count_against[c], m.count_against[c], count_tol(t.count_against[c]));
      if (t.kind == StatsKind::kApproach || t.speed_samples[c] == 0) continue;
      const bool both = m.speed_samples[c] > 0;
      add(ts.name, kind, "mean_speed_kmh", cls, t.mean_speed[c] * 3.6, both ? m.mean_speed[c] * 3.6 : kNaN, 1.0);
      add(ts.name, kind, "p85_speed_kmh", cls, t.p85_speed[c] * 3.6, both ? m.p85_speed[c] * 3.6 : kNaN, 2.0);
    }
    if (t.kind == StatsKind::kZone) {
      add(ts.name, kind, "occupancy_pct", "", 100.0 * t.occupancy, 100.0 * m.occupancy, 2.0);
      if (t.queue_max_vehicles > 0 || m.queue_max_vehicles > 0) {
        add(ts.name, kind, "queue_max_vehicles", "", t.queue_max_vehicles, m.queue_max_vehicles, 1.0);
        add(ts.name, kind, "queue_max_m", "", t.queue_max_m, m.queue_max_m, -1.0);
        add(ts.name, kind, "queue_mean_m", "", t.queue_mean_m, m.queue_mean_m, -1.0);
      }
    }
    if (t.kind == StatsKind::kLine && (t.headways > 0 || m.headways > 0)) {
      add(ts.name, kind, "headways", "", t.headways, m.headways, -1.0);
      add(ts.name, kind, "headway_mean_s", "", t.headway_mean_s, m.headways > 0 ? m.headway_mean_s : kNaN, -1.0);
      add(ts.name, kind, "gap_mean_s", "", t.gap_mean_s, m.headways > 0 ? m.gap_mean_s : kNaN, -1.0);
    }
  }

  // Events: each true one to the nearest measured one of its kind in time
  // (within 2 s, its place within 5 m); the measured left over are false.
  std::vector<bool> used(measured.events.size(), false);
  for (const NamedEvent& te : truth.events) {
    const TrafficEvent& t = te.event;
    TrafficEventRow r;
    r.kind = event_name(t.kind);
    r.truth_t = static_cast<double>(t.stamp_ns) * 1e-9;
    r.truth_value = t.value;
    r.x = t.x;
    r.y = t.y;
    r.parties = parties(t);
    const bool timed = t.kind == EventKind::kPet || t.kind == EventKind::kTtc;
    r.tolerance = t.kind == EventKind::kPet ? 0.2 : t.kind == EventKind::kTtc ? 0.3 : 1.0;
    int best = -1;
    double best_dt = 2.0;
    for (std::size_t i = 0; i < measured.events.size(); ++i) {
      const TrafficEvent& m = measured.events[i].event;
      if (used[i] || m.kind != t.kind || std::hypot(m.x - t.x, m.y - t.y) > 5.0) continue;
      const double dt = std::abs(static_cast<double>(m.stamp_ns - t.stamp_ns) * 1e-9);
      if (dt < best_dt) {
        best_dt = dt;
        best = static_cast<int>(i);
      }
    }
    ++s.events_true;
    if (best < 0) {
      r.ok = false;
      ++s.events_missed;
    } else {
      used[static_cast<std::size_t>(best)] = true;
      const TrafficEvent& m = measured.events[static_cast<std::size_t>(best)].event;
      r.measured_t = static_cast<double>(m.stamp_ns) * 1e-9;
      r.measured_value = m.value;
      r.ok = timed ? std::abs(m.value - t.value) <= r.tolerance + 1e-9 : best_dt <= r.tolerance + 1e-9;
    }
    ++s.checked;
    s.met += r.ok ? 1 : 0;
    s.events.push_back(r);
  }
  for (std::size_t i = 0; i < measured.events.size(); ++i) {
    if (used[i]) continue;
    const TrafficEvent& m = measured.events[i].event;
    TrafficEventRow r;
    r.kind = event_name(m.kind);
    r.measured_t = static_cast<double>(m.stamp_ns) * 1e-9;
    r.measured_value = m.value;
    r.x = m.x;
    r.y = m.y;
    r.parties = parties(m);
    r.ok = false;
    ++s.events_false;
    ++s.checked;
    s.events.push_back(r);
  }
  return s;
}

std::string traffic_table(const TrafficScore& s) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-22s %-9s %-19s %-11s %10s %10s %8s  %s\n", "traffic: zone", "kind", "measure", "class",
                "truth", "measured", "target", "");
  out += buf;
  for (const TrafficRow& r : s.rows) {
    char target[32] = "-";
    if (r.tolerance >= 0.0) std::snprintf(target, sizeof target, "±%g", r.tolerance);
    std::snprintf(buf, sizeof buf, "%-22s %-9s %-19s %-11s %10.2f %10.2f %8s  %s\n", r.zone.c_str(), r.kind.c_str(),
                  r.measure.c_str(), r.cls.c_str(), r.truth, r.measured, target,
                  r.tolerance < 0.0 ? ""
                  : r.ok            ? "ok"
                                    : "MISSED");
    out += buf;
  }
  for (const TrafficEventRow& e : s.events) {
    std::snprintf(buf, sizeof buf, "event %-26s %-20s truth t=%.2f value=%.3f  measured t=%.2f value=%.3f  at (%.1f, %.1f)  %s\n",
                  e.kind.c_str(), e.parties.c_str(), e.truth_t, e.truth_value, e.measured_t, e.measured_value, e.x, e.y,
                  e.ok                       ? "ok"
                  : std::isnan(e.truth_t)    ? "FALSE"
                  : std::isnan(e.measured_t) ? "MISSED"
                                             : "OFF");
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "traffic targets met: %d of %d; events: %d true, %d missed, %d false\n", s.met, s.checked,
                s.events_true, s.events_missed, s.events_false);
  out += buf;
  return out;
}

std::string traffic_json(const TrafficScore& s) {
  using nlohmann::json;
  auto num = [](double v) { return std::isnan(v) ? json(nullptr) : json(v); };
  json rows = json::array(), events = json::array();
  for (const TrafficRow& r : s.rows)
    rows.push_back({{"zone", r.zone},
                    {"kind", r.kind},
                    {"measure", r.measure},
                    {"class", r.cls},
                    {"truth", num(r.truth)},
                    {"measured", num(r.measured)},
                    {"tolerance", r.tolerance < 0.0 ? json(nullptr) : json(r.tolerance)},
                    {"ok", r.ok}});
  for (const TrafficEventRow& e : s.events)
    events.push_back({{"kind", e.kind},
                      {"parties", e.parties},
                      {"truth_t", num(e.truth_t)},
                      {"measured_t", num(e.measured_t)},
                      {"truth_value", num(e.truth_value)},
                      {"measured_value", num(e.measured_value)},
                      {"x", num(e.x)},
                      {"y", num(e.y)},
                      {"ok", e.ok}});
  return json{{"rows", rows},
              {"events", events},
              {"checked", s.checked},
              {"met", s.met},
              {"events_true", s.events_true},
              {"events_missed", s.events_missed},
              {"events_false", s.events_false}}
      .dump();
}

}  // namespace rt::eval
