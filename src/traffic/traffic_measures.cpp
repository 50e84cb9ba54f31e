#include "traffic/traffic_measures.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

namespace rt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool is_vehicle(ObjectClass c) noexcept {
  return c == ObjectClass::kCar || c == ObjectClass::kTruck || c == ObjectClass::kMotorcycle;
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) noexcept {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

double angle_between(double a, double b) noexcept {
  double d = std::fmod(std::abs(a - b), 2.0 * std::numbers::pi);
  return d > std::numbers::pi ? 2.0 * std::numbers::pi - d : d;
}

}  // namespace

const char* event_name(EventKind k) noexcept {
  switch (k) {
    case EventKind::kPet: return "pet";
    case EventKind::kTtc: return "ttc";
    case EventKind::kWrongWay: return "wrong_way";
    case EventKind::kPedestrianOnCarriageway: return "pedestrian_on_carriageway";
  }
  return "pet";
}

const char* stats_kind_name(StatsKind k) noexcept {
  switch (k) {
    case StatsKind::kLine: return "line";
    case StatsKind::kZone: return "zone";
    case StatsKind::kApproach: return "approach";
  }
  return "zone";
}

struct TrafficMeasures::Track {
  std::uint32_t id = 0;
  std::uint64_t seen_frame = 0;
  std::int64_t first_ns = 0;  // first frame it was seen
  bool has_prev = false;
  double x = 0.0, y = 0.0, vx = 0.0, vy = 0.0, speed = 0.0, yaw = 0.0, length = 0.0, width = 0.0;
  ObjectClass object_class = ObjectClass::kOther;
  std::uint64_t inside = 0;        // zones the centre is in
  std::uint64_t counted_with = 0;  // lines crossed in their direction
  std::uint64_t counted_against = 0;
  int origin = -1;              // first origin zone
  std::uint64_t movements = 0;  // approaches counted
  std::array<double, kMaxTrafficZones> visit_sum{};
  std::array<std::uint32_t, kMaxTrafficZones> visit_n{};
  std::int64_t wrong_since_ns = 0;
  bool wrong_reported = false;
  std::int64_t ped_since_ns = 0;
  bool ped_reported = false;

  TrackSnapshot snapshot(std::int64_t now) const noexcept { return {id, object_class, x, y, vx, vy, yaw, length, width, now}; }
};

struct TrafficMeasures::Bin {
  std::int64_t len_ns = 0;
  std::int64_t index = 0;
  bool open = false;
  std::vector<ZoneStats> stats;  // lines, zones, approaches
};

TrafficMeasures::TrafficMeasures(const TrafficConfig& config) : config_(config) {
  if (!config_.enabled()) return;
  n_lines_ = std::min(config_.lines.size(), kMaxTrafficZones);
  n_zones_ = std::min(config_.zones.size(), kMaxTrafficZones);
  n_approaches_ = std::min(config_.approaches.size(), kMaxTrafficZones);
  n_stats_ = n_lines_ + n_zones_ + n_approaches_;
  for (std::size_t i = 0; i < n_lines_; ++i) {
    const double h = config_.lines[i].heading_deg * kDeg;
    line_dir_.push_back({std::cos(h), std::sin(h)});
  }
  for (std::size_t z = 0; z < n_zones_; ++z) {
    const TrafficZone& zone = config_.zones[z];
    const double h = zone.heading_deg * kDeg;
    zone_dir_.push_back({std::cos(h), std::sin(h)});
    std::array<double, 4> box{1e300, 1e300, -1e300, -1e300};
    for (const auto& p : zone.vertices) {
      box[0] = std::min(box[0], p[0]);
      box[1] = std::min(box[1], p[1]);
      box[2] = std::max(box[2], p[0]);
      box[3] = std::max(box[3], p[1]);
    }
    zone_box_.push_back(box);
  }
  auto zone_index = [&](const std::string& name) {
    for (std::size_t z = 0; z < n_zones_; ++z)
      if (config_.zones[z].name == name) return static_cast<int>(z);
    return -1;
  };
  for (std::size_t a = 0; a < n_approaches_; ++a) {
    const int o = zone_index(config_.approaches[a].origin), d = zone_index(config_.approaches[a].destination);
    approach_ends_.push_back({o, d});
    if (o >= 0) origin_mask_ |= std::uint64_t{1} << o;
  }

  for (std::size_t z = 0; z < n_zones_; ++z) {
    const TrafficZone& zone = config_.zones[z];
    double front = -1e300;
    for (const auto& p : zone.vertices) front = std::max(front, p[0] * zone_dir_[z][0] + p[1] * zone_dir_[z][1]);
    zone_front_.push_back(front);
    if (zone.kind == TrafficZone::Kind::kStopArea || (zone.kind == TrafficZone::Kind::kLane && zone.directed))
      queue_mask_ |= std::uint64_t{1} << z;
  }
  line_last_.assign(n_lines_, LineLast{});

  const std::size_t max_tracks = static_cast<std::size_t>(std::max(config_.max_tracks, 1));
  tracks_.reserve(max_tracks);
  bodies_.reserve(max_tracks);
  by_x_.reserve(max_tracks);
  queue_scratch_.reserve(4 * max_tracks);
  std::size_t cap = 1;
  while (cap < 2 * max_tracks) cap <<= 1;
  index_.assign(cap, -1);
  index_mask_ = cap - 1;

  const std::size_t n_int = std::min(config_.intervals_s.size(), kMaxTrafficIntervals);
  bins_.resize(n_int);
  for (std::size_t i = 0; i < n_int; ++i) {
    Bin& b = bins_[i];
    b.len_ns = static_cast<std::int64_t>(std::llround(config_.intervals_s[i] * 1e9));
    b.stats.resize(n_stats_);
    for (std::size_t s = 0; s < n_stats_; ++s) {
      ZoneStats& z = b.stats[s];
      z.interval_s = config_.intervals_s[i];
      if (s < n_lines_) {
        z.kind = StatsKind::kLine;
        z.index = static_cast<std::uint16_t>(s);
        z.name = config_.lines[s].name.c_str();
      } else if (s < n_lines_ + n_zones_) {
        z.kind = StatsKind::kZone;
        z.index = static_cast<std::uint16_t>(s - n_lines_);
        z.name = config_.zones[s - n_lines_].name.c_str();
      } else {
        z.kind = StatsKind::kApproach;
        z.index = static_cast<std::uint16_t>(s - n_lines_ - n_zones_);
        z.name = config_.approaches[z.index].name.c_str();
      }
    }
  }
  const std::size_t max_samples = static_cast<std::size_t>(config_.max_speed_samples);
  samples_.assign(n_int * n_stats_ * kNumClasses * max_samples, 0.0F);
  scratch_.assign(max_samples, 0.0F);

  // PET grid over the zones and lines, 5 m around.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto add = [&](const std::array<double, 2>& p) {
    x0 = std::min(x0, p[0]);
    y0 = std::min(y0, p[1]);
    x1 = std::max(x1, p[0]);
    y1 = std::max(y1, p[1]);
  };
  for (const auto& z : config_.zones)
    for (const auto& p : z.vertices) add(p);
  for (const auto& l : config_.lines) {
    add(l.from);
    add(l.to);
  }
  grid_x0_ = x0 - 5.0;
  grid_y0_ = y0 - 5.0;
  grid_nx_ = static_cast<int>(std::ceil((x1 - x0 + 10.0) / config_.pet_cell));
  grid_ny_ = static_cast<int>(std::ceil((y1 - y0 + 10.0) / config_.pet_cell));
  if (static_cast<double>(grid_nx_) * grid_ny_ > static_cast<double>(kMaxPetCells)) grid_nx_ = grid_ny_ = 0;
  grid_.assign(static_cast<std::size_t>(grid_nx_) * static_cast<std::size_t>(grid_ny_), Cell{});

  pairs_.assign(256, PairMemory{});
  ttc_runs_.assign(256, TtcRun{});
  stats_out_.reserve(2 * n_int * n_stats_);
  events_out_.reserve(kMaxEventsPerFrame);
}

TrafficMeasures::~TrafficMeasures() = default;

const std::vector<ZoneStats>& TrafficMeasures::open_stats(std::size_t i) const noexcept {
  static const std::vector<ZoneStats> none;
  return i < bins_.size() && bins_[i].open ? bins_[i].stats : none;
}

int TrafficMeasures::zone_at(double x, double y) const noexcept {
  for (std::size_t z = 0; z < n_zones_; ++z) {
    const auto& b = zone_box_[z];
    if (x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3] && point_in_polygon(config_.zones[z].vertices, x, y))
      return static_cast<int>(z);
  }
  return -1;
}

TrafficMeasures::Track* TrafficMeasures::find_or_add(std::uint32_t id) {
  std::size_t h = (static_cast<std::size_t>(id) * 2654435761U) & index_mask_;
  while (index_[h] >= 0) {
    Track& t = tracks_[static_cast<std::size_t>(index_[h])];
    if (t.id == id) return &t;
    h = (h + 1) & index_mask_;
  }
  if (tracks_.size() == tracks_.capacity()) return nullptr;
  index_[h] = static_cast<std::int32_t>(tracks_.size());
  tracks_.emplace_back();
  tracks_.back().id = id;
  return &tracks_.back();
}

void TrafficMeasures::rebuild_index() {
  std::fill(index_.begin(), index_.end(), -1);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    std::size_t h = (static_cast<std::size_t>(tracks_[i].id) * 2654435761U) & index_mask_;
    while (index_[h] >= 0) h = (h + 1) & index_mask_;
    index_[h] = static_cast<std::int32_t>(i);
  }
}

void TrafficMeasures::add_speed_sample(std::size_t stat, ObjectClass c, double speed) {
  const std::size_t max_samples = static_cast<std::size_t>(config_.max_speed_samples);
  const auto ci = static_cast<std::size_t>(c);
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    ZoneStats& s = bins_[i].stats[stat];
    const std::uint32_t n = s.speed_samples[ci];
    if (n >= max_samples) {
      ++step_stats_.samples_dropped;
      continue;
    }
    samples_[((i * n_stats_ + stat) * kNumClasses + ci) * max_samples + n] = static_cast<float>(speed);
    s.speed_samples[ci] = n + 1;
    s.mean_speed[ci] += speed;  // a sum until the interval closes
  }
}

// Followed for less than event_min_age_s: its velocity has not settled, it takes no part in PET and TTC.
bool TrafficMeasures::young(const Track& t, std::int64_t now) const noexcept {
  return static_cast<double>(now - t.first_ns) * 1e-9 < config_.event_min_age_s - 1e-6;
}

void TrafficMeasures::end_visit(Track& t, std::size_t z) {
  if (t.visit_n[z] > 0) add_speed_sample(n_lines_ + z, t.object_class, t.visit_sum[z] / t.visit_n[z]);
  t.visit_sum[z] = 0.0;
  t.visit_n[z] = 0;
}

void TrafficMeasures::emit(const TrafficEvent& e) {
  if (events_out_.size() < kMaxEventsPerFrame) events_out_.push_back(e);
  else ++step_stats_.events_dropped;
}

// An event of one party, at its place in `zone`.
void TrafficMeasures::emit_single(EventKind kind, const Track& t, int zone, double value, std::int64_t now) {
  TrafficEvent e;
  e.kind = kind;
  e.stamp_ns = now;
  e.zone = zone;
  e.zone_name = config_.zones[static_cast<std::size_t>(zone)].name.c_str();
  e.x = t.x;
  e.y = t.y;
  e.value = value;
  e.a = t.snapshot(now);
  emit(e);
}

bool TrafficMeasures::seen_pair(std::uint32_t a, std::uint32_t b, EventKind kind, std::int64_t now) {
  if (a > b) std::swap(a, b);
  const auto repeat_ns = static_cast<std::int64_t>(config_.event_repeat_s * 1e9);
  for (PairMemory& p : pairs_) {
    if (p.a == a && p.b == b && p.kind == kind && p.last_ns != 0 && now - p.last_ns < repeat_ns) {
      p.last_ns = now;
      return true;
    }
  }
  pairs_[next_pair_] = {a, b, kind, now};
  next_pair_ = (next_pair_ + 1) % pairs_.size();
  return false;
}

int TrafficMeasures::ttc_run(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  TtcRun* oldest = &ttc_runs_.front();
  for (TtcRun& r : ttc_runs_) {
    if (r.last_frame != 0 && r.a == a && r.b == b) {
      if (r.last_frame == frame_) return r.frames;  // counted this frame already
      r.frames = r.last_frame + 1 == frame_ ? r.frames + 1 : 1;
      r.last_frame = frame_;
      return r.frames;
    }
    if (r.last_frame < oldest->last_frame) oldest = &r;
  }
  *oldest = {a, b, frame_, 1};
  return 1;
}

void TrafficMeasures::roll_bins(std::int64_t now) {
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    Bin& b = bins_[i];
    const std::int64_t idx = floor_div(now, b.len_ns);
    if (b.open && idx != b.index) close_bin(i, (b.index + 1) * b.len_ns);
    if (!b.open) {
      b.open = true;
      b.index = idx;
      for (ZoneStats& s : b.stats) {
        s.start_ns = idx * b.len_ns;
        s.end_ns = (idx + 1) * b.len_ns;
      }
    }
  }
}

void TrafficMeasures::close_bin(std::size_t i, std::int64_t end_ns) {
  Bin& b = bins_[i];
  const std::size_t max_samples = static_cast<std::size_t>(config_.max_speed_samples);
  for (std::size_t st = 0; st < n_stats_; ++st) {
    ZoneStats& s = b.stats[st];
    s.end_ns = end_ns;
    s.occupancy = s.frames > 0 ? static_cast<double>(s.occupied_frames) / s.frames : 0.0;
    if (s.frames > 0) {  // sums until the interval closes
      s.queue_mean_m /= s.frames;
      s.queue_mean_vehicles /= s.frames;
    }
    if (s.headways > 0) {
      s.headway_mean_s /= s.headways;
      s.gap_mean_s /= s.headways;
    }
    for (std::size_t c = 0; c < static_cast<std::size_t>(kNumClasses); ++c) {
      const std::size_t n = s.speed_samples[c];
      if (n == 0) continue;
      s.mean_speed[c] /= static_cast<double>(n);
      const float* src = &samples_[((i * n_stats_ + st) * kNumClasses + c) * max_samples];
      std::copy(src, src + n, scratch_.begin());
      // Nearest rank: the smallest sample with at least 85 % of them at or below it.
      const auto rank = static_cast<std::size_t>(std::ceil(0.85 * static_cast<double>(n))) - 1;
      std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(rank),
                       scratch_.begin() + static_cast<std::ptrdiff_t>(n));
      s.p85_speed[c] = scratch_[rank];
    }
    stats_out_.push_back(s);
    // Reset for the next interval (name, kind, index stay).
    s.frames = s.occupied_frames = 0;
    s.occupancy = 0.0;
    s.count = {};
    s.count_against = {};
    s.speed_samples = {};
    s.mean_speed = {};
    s.p85_speed = {};
    s.queue_mean_m = s.queue_max_m = s.queue_mean_vehicles = 0.0;
    s.queue_max_vehicles = 0;
    s.headways = 0;
    s.headway_mean_s = s.headway_min_s = s.gap_mean_s = s.gap_min_s = 0.0;
  }
  b.open = false;
}

// A vehicle counted on a line: when its centre crossed (between the last
// frame and this one, linearly), its front and rear a half length before and
// after; the headway and gap to the vehicle counted before it.
void TrafficMeasures::count_crossing(std::size_t l, const Track& t, double px, double py, std::int64_t now) {
  const CountLine& line = config_.lines[l];
  const double nx = -(line.to[1] - line.from[1]), ny = line.to[0] - line.from[0];
  const double d0 = (px - line.from[0]) * nx + (py - line.from[1]) * ny;
  const double d1 = (t.x - line.from[0]) * nx + (t.y - line.from[1]) * ny;
  const double f = d0 != d1 ? std::clamp(d0 / (d0 - d1), 0.0, 1.0) : 1.0;
  const double centre_ns = static_cast<double>(last_ns_) + f * static_cast<double>(now - last_ns_);
  const double half_ns = t.speed > 0.1 ? 0.5 * t.length / t.speed * 1e9 : 0.0;
  const auto front_ns = static_cast<std::int64_t>(centre_ns - half_ns);
  const auto rear_ns = static_cast<std::int64_t>(centre_ns + half_ns);
  LineLast& last = line_last_[l];
  if (last.valid) {
    const double headway = static_cast<double>(front_ns - last.front_ns) * 1e-9;
    const double gap = static_cast<double>(front_ns - last.rear_ns) * 1e-9;
    for (Bin& b : bins_) {
      ZoneStats& s = b.stats[l];
      s.headway_min_s = s.headways == 0 ? headway : std::min(s.headway_min_s, headway);
      s.gap_min_s = s.headways == 0 ? gap : std::min(s.gap_min_s, gap);
      s.headway_mean_s += headway;
      s.gap_mean_s += gap;
      ++s.headways;
    }
  }
  last = {true, front_ns, rear_ns};
}

// The queue of each stop area and directed lane: its vehicles slower than
// queue_speed, from the zone's front edge back, as long as the space from the
// edge (then from a queued vehicle's rear) to the next front is at most queue_gap.
void TrafficMeasures::measure_queues() {
  if (queue_mask_ == 0) return;
  queue_scratch_.clear();
  for (const Track& t : tracks_) {
    std::uint64_t zones = t.inside & queue_mask_;
    if (zones == 0 || !is_vehicle(t.object_class) || t.speed >= config_.queue_speed) continue;
    while (zones != 0 && queue_scratch_.size() < queue_scratch_.capacity()) {
      const auto z = static_cast<std::size_t>(std::countr_zero(zones));
      zones &= zones - 1;
      const double along = t.x * zone_dir_[z][0] + t.y * zone_dir_[z][1];
      // The box's extent along the lane.
      const double dyaw = t.yaw - std::atan2(zone_dir_[z][1], zone_dir_[z][0]);
      const double half = 0.5 * (std::abs(std::cos(dyaw)) * t.length + std::abs(std::sin(dyaw)) * t.width);
      queue_scratch_.push_back({static_cast<std::uint32_t>(z), along + half, along - half});
    }
  }
  std::sort(queue_scratch_.begin(), queue_scratch_.end(),
            [](const QueueEntry& a, const QueueEntry& b) { return a.zone != b.zone ? a.zone < b.zone : a.front > b.front; });
  for (std::size_t i = 0; i < queue_scratch_.size();) {
    const std::uint32_t z = queue_scratch_[i].zone;
    double edge = zone_front_[z];
    std::uint32_t n = 0;
    for (; i < queue_scratch_.size() && queue_scratch_[i].zone == z; ++i) {
      if (edge - queue_scratch_[i].front > config_.queue_gap) {
        while (i < queue_scratch_.size() && queue_scratch_[i].zone == z) ++i;
        break;
      }
      edge = std::min(edge, queue_scratch_[i].rear);
      ++n;
    }
    if (n == 0) continue;
    const double metres = zone_front_[z] - edge;
    for (Bin& b : bins_) {
      ZoneStats& s = b.stats[n_lines_ + z];
      s.queue_mean_m += metres;
      s.queue_mean_vehicles += n;
      s.queue_max_m = std::max(s.queue_max_m, metres);
      s.queue_max_vehicles = std::max(s.queue_max_vehicles, n);
    }
  }
}

void TrafficMeasures::update_track(Track& t, const TrackedObject& o, std::int64_t now) {
  double x = o.state[0], y = o.state[1], vx = o.state[2], vy = o.state[3], yaw = o.state[4];
  if (config_.frame == TrafficFrame::kMap) {
    const double r = o.map_yaw - o.state[4], c = std::cos(r), s = std::sin(r);
    x = o.map_x;
    y = o.map_y;
    const double mvx = c * vx - s * vy, mvy = s * vx + c * vy;
    vx = mvx;
    vy = mvy;
    yaw = o.map_yaw;
  }
  const double px = t.x, py = t.y;
  const bool had_prev = t.has_prev;
  t.x = x;
  t.y = y;
  t.vx = vx;
  t.vy = vy;
  t.yaw = yaw;
  t.speed = std::sqrt(vx * vx + vy * vy);
  t.length = o.dims[0];
  t.width = o.dims[1];
  t.object_class = o.object_class;
  t.has_prev = true;
  t.seen_frame = frame_;
  const auto ci = static_cast<std::size_t>(t.object_class);

  // Count lines: the segment from the last position to this one crosses the line.
  if (had_prev) {
    for (std::size_t l = 0; l < n_lines_; ++l) {
      const CountLine& line = config_.lines[l];
      if (!segments_intersect({px, py}, {x, y}, line.from, line.to)) continue;
      const double nx = -(line.to[1] - line.from[1]), ny = line.to[0] - line.from[0];
      const double motion = (x - px) * nx + (y - py) * ny;
      const double dir = line_dir_[l][0] * nx + line_dir_[l][1] * ny;
      if (motion == 0.0) continue;
      const std::uint64_t bit = std::uint64_t{1} << l;
      const bool with = (motion > 0.0) == (dir > 0.0);
      if (with && (t.counted_with & bit) == 0) {
        t.counted_with |= bit;
        for (Bin& b : bins_) ++b.stats[l].count[ci];
        add_speed_sample(l, t.object_class, t.speed);
        if (is_vehicle(t.object_class)) count_crossing(l, t, px, py, now);
      } else if (!with && (t.counted_against & bit) == 0) {
        t.counted_against |= bit;
        for (Bin& b : bins_) ++b.stats[l].count_against[ci];
      }
    }
  }

  // Zones.
  std::uint64_t inside = 0;
  for (std::size_t z = 0; z < n_zones_; ++z) {
    const auto& b = zone_box_[z];
    if (x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3] && point_in_polygon(config_.zones[z].vertices, x, y))
      inside |= std::uint64_t{1} << z;
  }
  const std::uint64_t entered = inside & ~t.inside, left = t.inside & ~inside;
  for (std::size_t z = 0; z < n_zones_; ++z) {
    const std::uint64_t bit = std::uint64_t{1} << z;
    if (left & bit) end_visit(t, z);
    if (entered & bit)
      for (Bin& b : bins_) ++b.stats[n_lines_ + z].count[ci];
    if (inside & bit) {
      t.visit_sum[z] += t.speed;
      ++t.visit_n[z];
    }
  }
  t.inside = inside;

  // Turning movements: the first origin zone, then a destination entered.
  if (t.origin < 0 && (entered & origin_mask_) != 0) {
    for (std::size_t z = 0; z < n_zones_; ++z)
      if ((entered & origin_mask_) & (std::uint64_t{1} << z)) {
        t.origin = static_cast<int>(z);
        break;
      }
  } else if (t.origin >= 0 && entered != 0) {
    for (std::size_t a = 0; a < n_approaches_; ++a) {
      const std::uint64_t abit = std::uint64_t{1} << a;
      if (approach_ends_[a][0] != t.origin || (t.movements & abit) != 0 || approach_ends_[a][1] < 0) continue;
      if ((entered & (std::uint64_t{1} << approach_ends_[a][1])) == 0) continue;
      t.movements |= abit;
      for (Bin& b : bins_) ++b.stats[n_lines_ + n_zones_ + a].count[ci];
    }
  }

  // Wrong way: a vehicle against a directed lane.
  int wrong_zone = -1;
  double against = 0.0;
  bool in_directed = false;
  if (is_vehicle(t.object_class)) {
    for (std::size_t z = 0; z < n_zones_; ++z) {
      if ((inside & (std::uint64_t{1} << z)) == 0 || !config_.zones[z].directed) continue;
      in_directed = true;
      const double along = vx * zone_dir_[z][0] + vy * zone_dir_[z][1];
      if (-along > config_.wrong_way_speed) {
        wrong_zone = static_cast<int>(z);
        against = -along;
        break;
      }
    }
  }
  if (wrong_zone >= 0) {
    if (t.wrong_since_ns == 0) t.wrong_since_ns = now;
    if (!t.wrong_reported && static_cast<double>(now - t.wrong_since_ns) * 1e-9 >= config_.wrong_way_duration_s - 1e-6) {
      t.wrong_reported = true;
      emit_single(EventKind::kWrongWay, t, wrong_zone, against, now);
    }
  } else {
    t.wrong_since_ns = 0;
    if (!in_directed) t.wrong_reported = false;
  }

  // A pedestrian on the carriageway outside a crosswalk.
  if (t.object_class == ObjectClass::kPedestrian) {
    int carriageway = -1;
    bool crosswalk = false;
    for (std::size_t z = 0; z < n_zones_; ++z) {
      if ((inside & (std::uint64_t{1} << z)) == 0) continue;
      if (config_.zones[z].kind == TrafficZone::Kind::kCrosswalk) crosswalk = true;
      else if (carriageway < 0 && config_.zones[z].carriageway()) carriageway = static_cast<int>(z);
    }
    if (carriageway >= 0 && !crosswalk) {
      if (t.ped_since_ns == 0) t.ped_since_ns = now;
      const double on_s = static_cast<double>(now - t.ped_since_ns) * 1e-9;
      if (!t.ped_reported && on_s >= config_.pedestrian_duration_s - 1e-6) {
        t.ped_reported = true;
        emit_single(EventKind::kPedestrianOnCarriageway, t, carriageway, on_s, now);
      }
    } else {
      t.ped_since_ns = 0;
      t.ped_reported = false;
    }
  }
}

// The ground cells a track covers: cells whose centre lies in its box, the
// box stretched along the motion by half a frame's travel (no cell is
// skipped at speed) and across it to at least one cell (no narrow path slips
// between cell centres). A moving track writes when its rear passes each
// covered cell centre (extrapolated at its speed); a track whose front
// reaches a cell centre that another left less than pet_threshold_s before
// makes a PET: arrival of the second minus departure of the first.
void TrafficMeasures::pet_cells(Track& t, std::int64_t now, double dt) {
  if (grid_.empty() || young(t, now)) return;
  const double cell = config_.pet_cell;
  const bool moving = t.speed >= config_.min_speed;
  // The motion's axes (the box's own while standing).
  const double heading = moving ? std::atan2(t.vy, t.vx) : t.yaw;
  const double c = std::cos(heading), s = std::sin(heading);
  const double phi = t.yaw - heading, cp = std::abs(std::cos(phi)), sp = std::abs(std::sin(phi));
  const double hl = 0.5 * t.length, hw = 0.5 * t.width;
  const double along = cp * hl + sp * hw;  // half extent along the motion
  const double test_along = std::max(along, 0.5 * cell) + 0.5 * t.speed * dt;
  const double test_lat = std::max(sp * hl + cp * hw, 0.5 * cell);
  const double ex = std::abs(c) * test_along + std::abs(s) * test_lat, ey = std::abs(s) * test_along + std::abs(c) * test_lat;
  const int ix0 = std::max(0, static_cast<int>(std::floor((t.x - ex - grid_x0_) / cell)));
  const int iy0 = std::max(0, static_cast<int>(std::floor((t.y - ey - grid_y0_) / cell)));
  const int ix1 = std::min(grid_nx_ - 1, static_cast<int>(std::floor((t.x + ex - grid_x0_) / cell)));
  const int iy1 = std::min(grid_ny_ - 1, static_cast<int>(std::floor((t.y + ey - grid_y0_) / cell)));
  const auto threshold_ns = static_cast<std::int64_t>(config_.pet_threshold_s * 1e9);
  bool reported = false;
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      const double gx = grid_x0_ + (ix + 0.5) * cell, gy = grid_y0_ + (iy + 0.5) * cell;
      const double u = c * (gx - t.x) + s * (gy - t.y), v = -s * (gx - t.x) + c * (gy - t.y);
      if (std::abs(u) > test_along || std::abs(v) > test_lat) continue;
      Cell& g = grid_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(grid_nx_) + static_cast<std::size_t>(ix)];
      const auto arrive_ns = moving ? now - static_cast<std::int64_t>((along - u) / t.speed * 1e9) : now;
      const auto leave_ns = moving ? now + static_cast<std::int64_t>((u + along) / t.speed * 1e9) : now;
      if (!reported && moving && g.written_ns != 0 && g.id != t.id && g.moving && arrive_ns - g.leave_ns < threshold_ns &&
          now - g.written_ns < threshold_ns + 1'000'000'000LL &&
          angle_between(g.heading, heading) >= config_.pet_min_angle_deg * kDeg &&
          !(t.object_class == ObjectClass::kPedestrian && g.object_class == ObjectClass::kPedestrian)) {
        if (!seen_pair(g.id, t.id, EventKind::kPet, now)) {
          TrafficEvent e;
          e.kind = EventKind::kPet;
          e.stamp_ns = now;
          e.x = gx;
          e.y = gy;
          e.zone = zone_at(e.x, e.y);
          if (e.zone >= 0) e.zone_name = config_.zones[static_cast<std::size_t>(e.zone)].name.c_str();
          e.value = std::max(0.0, static_cast<double>(arrive_ns - g.leave_ns) * 1e-9);
          e.a = g.snapshot;
          e.b = t.snapshot(now);
          e.has_b = true;
          emit(e);
        }
        reported = true;
      }
      g.id = t.id;
      g.object_class = t.object_class;
      g.moving = moving;
      g.written_ns = now;
      g.leave_ns = leave_ns;
      g.heading = heading;
      g.snapshot = t.snapshot(now);
    }
  }
}

// Constant-velocity prediction of every pair; each box is covered by up to
// three circles along its length (radius: the half diagonal of its third).
void TrafficMeasures::ttc_pairs(std::int64_t now) {
  const double horizon = config_.ttc_threshold_s;
  // Each track's circles and reach (how far it can get within the horizon,
  // plus half its size), once per frame, in a compact array sorted by x: a
  // pair farther apart in x than both reaches cannot touch in time.
  bodies_.clear();
  by_x_.clear();
  double max_reach = 0.0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    if (young(t, now)) continue;
    TtcBody b;
    b.slot = static_cast<std::uint32_t>(i);
    b.x = t.x;
    b.y = t.y;
    b.vx = t.vx;
    b.vy = t.vy;
    b.moving = t.speed >= config_.min_speed;
    b.pedestrian = t.object_class == ObjectClass::kPedestrian;
    b.reach = t.speed * horizon + 0.5 * (t.length + t.width);
    const double w = std::max(t.width, 0.1), l = std::max(t.length, w);
    const int k = std::clamp(static_cast<int>(std::ceil(l / w - 1e-9)), 1, 3);
    const double seg = l / k;
    b.radius = 0.5 * std::sqrt(seg * seg + w * w);
    b.bound = 0.5 * (l - seg) + b.radius;
    b.n = k;
    const double cs = std::cos(t.yaw), sn = std::sin(t.yaw);
    for (int m = 0; m < k; ++m) {
      const double off = (m + 0.5) * seg - 0.5 * l;
      b.c[static_cast<std::size_t>(m)] = {t.x + cs * off, t.y + sn * off};
    }
    max_reach = std::max(max_reach, b.reach);
    by_x_.emplace_back(b.x, static_cast<std::uint32_t>(bodies_.size()));
    bodies_.push_back(b);
  }
  std::sort(by_x_.begin(), by_x_.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  for (std::size_t i = 0; i < by_x_.size(); ++i) {
    const TtcBody& p = bodies_[by_x_[i].second];
    const double x_limit = p.x + p.reach + max_reach;
    for (std::size_t j = i + 1; j < by_x_.size() && by_x_[j].first <= x_limit; ++j) {
      const TtcBody& q = bodies_[by_x_[j].second];
      if (!p.moving && !q.moving) continue;
      if (p.pedestrian && q.pedestrian) continue;
      const double dx = q.x - p.x, dy = q.y - p.y;
      const double reach = p.reach + q.reach;
      if (dx * dx + dy * dy > reach * reach) continue;
      // The party earlier in the track list is the first (as the list order goes).
      const TtcBody& ba = p.slot < q.slot ? p : q;
      const TtcBody& bb = p.slot < q.slot ? q : p;
      const Track& a = tracks_[ba.slot];
      const Track& b = tracks_[bb.slot];
      const double rvx = bb.vx - ba.vx, rvy = bb.vy - ba.vy;
      const double qa = rvx * rvx + rvy * rvy;
      if (qa < 1e-6 || qa < config_.ttc_min_closing_speed * config_.ttc_min_closing_speed) continue;
      // The bounding circles' closest approach within the horizon: farther
      // apart than their radii, no circles of theirs touch.
      const double ddx = bb.x - ba.x, ddy = bb.y - ba.y;
      const double t_near = std::clamp(-(ddx * rvx + ddy * rvy) / qa, 0.0, horizon);
      const double nx = ddx + rvx * t_near, ny = ddy + rvy * t_near, bound = ba.bound + bb.bound;
      if (nx * nx + ny * ny > bound * bound) continue;
      const auto& ca = ba.c;
      const auto& cb = bb.c;
      const int ka = ba.n, kb = bb.n;
      const double r = ba.radius + bb.radius;
      double best = horizon;
      bool overlapping = false, found = false;
      for (int m = 0; m < ka && !overlapping; ++m) {
        for (int n = 0; n < kb; ++n) {
          const double px = cb[static_cast<std::size_t>(n)][0] - ca[static_cast<std::size_t>(m)][0];
          const double py = cb[static_cast<std::size_t>(n)][1] - ca[static_cast<std::size_t>(m)][1];
          const double qc = px * px + py * py - r * r;
          if (qc <= 0.0) {
            overlapping = true;  // touching now: together, not on a collision course
            break;
          }
          const double qb = 2.0 * (px * rvx + py * rvy);
          const double disc = qb * qb - 4.0 * qa * qc;
          if (qb >= 0.0 || disc < 0.0) continue;
          const double t = (-qb - std::sqrt(disc)) / (2.0 * qa);
          if (t > 0.0 && t < best) {
            best = t;
            found = true;
          }
        }
      }
      if (overlapping || !found) continue;
      if (ttc_run(a.id, b.id) < config_.ttc_min_frames) continue;
      if (seen_pair(a.id, b.id, EventKind::kTtc, now)) continue;
      TrafficEvent e;
      e.kind = EventKind::kTtc;
      e.stamp_ns = now;
      e.x = 0.5 * (a.x + a.vx * best + b.x + b.vx * best);
      e.y = 0.5 * (a.y + a.vy * best + b.y + b.vy * best);
      e.zone = zone_at(e.x, e.y);
      if (e.zone >= 0) e.zone_name = config_.zones[static_cast<std::size_t>(e.zone)].name.c_str();
      e.value = best;
      e.a = a.snapshot(now);
      e.b = b.snapshot(now);
      e.has_b = true;
      emit(e);
    }
  }
}

void TrafficMeasures::step(const ObjectList& list) {
  stats_out_.clear();
  events_out_.clear();
  step_stats_ = {};
  if (!enabled()) return;
  const std::int64_t now = list.sensor_stamp_ns;
  if (last_ns_ != 0 && now < last_ns_) {  // time went back: start over
    tracks_.clear();
    rebuild_index();
    std::fill(grid_.begin(), grid_.end(), Cell{});
    std::fill(line_last_.begin(), line_last_.end(), LineLast{});
  }
  const double dt = last_ns_ != 0 && now > last_ns_ ? std::min(1.0, static_cast<double>(now - last_ns_) * 1e-9) : 0.1;
  roll_bins(now);
  ++frame_;
  std::uint64_t occupied = 0;
  for (const TrackedObject& o : list.objects) {
    if (!o.confirmed) continue;
    ++step_stats_.tracks;
    Track* t = find_or_add(o.id);
    if (t == nullptr) {
      ++step_stats_.tracks_dropped;
      continue;
    }
    update_track(*t, o, now);
    occupied |= t->inside;
    if (t->first_ns == 0) t->first_ns = now;
    pet_cells(*t, now, dt);
  }
  for (Bin& b : bins_) {
    for (std::size_t z = 0; z < n_zones_; ++z) {
      ZoneStats& s = b.stats[n_lines_ + z];
      ++s.frames;
      if (occupied & (std::uint64_t{1} << z)) ++s.occupied_frames;
    }
    for (std::size_t l = 0; l < n_lines_; ++l) ++b.stats[l].frames;
    for (std::size_t a = 0; a < n_approaches_; ++a) ++b.stats[n_lines_ + n_zones_ + a].frames;
  }
  // Tracks gone from the list: their visits end.
  bool removed = false;
  for (std::size_t i = 0; i < tracks_.size();) {
    Track& t = tracks_[i];
    if (t.seen_frame == frame_) {
      ++i;
      continue;
    }
    for (std::size_t z = 0; z < n_zones_; ++z)
      if (t.inside & (std::uint64_t{1} << z)) end_visit(t, z);
    if (i + 1 != tracks_.size()) t = tracks_.back();
    tracks_.pop_back();
    removed = true;
  }
  if (removed) rebuild_index();
  measure_queues();
  ttc_pairs(now);
  last_ns_ = now;
}

void TrafficMeasures::flush() {
  stats_out_.clear();
  events_out_.clear();
  if (!enabled()) return;
  for (Track& t : tracks_) {
    for (std::size_t z = 0; z < n_zones_; ++z)
      if (t.inside & (std::uint64_t{1} << z)) end_visit(t, z);
  }
  for (std::size_t i = 0; i < bins_.size(); ++i)
    if (bins_[i].open) close_bin(i, last_ns_);
}

}  // namespace rt
