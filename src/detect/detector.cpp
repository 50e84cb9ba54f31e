#include "detect/detector.hpp"

#include <algorithm>
#include <cmath>

#include "core/portable_math.hpp"
#include "core/relative_motion.hpp"

namespace rt {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// A group's ground-plane extent as an axis-aligned box.
Box2 extent_of(float x0, float x1, float y0, float y1) noexcept {
  return {0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0, static_cast<double>(x1 - x0), static_cast<double>(y1 - y0)};
}

bool inside_box(const Box2& b, double margin, double x, double y) noexcept {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double dx = x - b.x, dy = y - b.y;
  const double u = dx * c + dy * s, v = -dx * s + dy * c;
  return std::abs(u) <= 0.5 * b.l + margin && std::abs(v) <= 0.5 * b.w + margin;
}
}  // namespace

Detector::Detector(const DetectionConfig& config, std::size_t max_points, std::size_t max_detections, const ViewLimits& view)
    : config_(config), max_detections_(max_detections), view_(view) {
  clusterer_.reserve(max_points);
  info_.reserve(max_points);
  parent_.reserve(max_points);
  owner_.reserve(max_points);
  group_head_.reserve(max_points);
  next_.reserve(max_points);
  hint_next_.reserve(max_points);
  head_.reserve(max_detections);
  points_.reserve(max_points);
  carved_.reserve(max_points);
  held_by_.reserve(max_points);
  held_next_.reserve(max_points);
  held_head_.reserve(max_detections);
  holders_.reserve(max_detections);
  claim_.reserve(max_detections);
  claim_box_.reserve(max_detections);
  claims_.reserve(max_points);
  rivals_.reserve(max_detections);
  rival_frames_.reserve(max_detections);
  gx_.reserve(max_points);
  gy_.reserve(max_points);
  sx_.reserve(max_points);
  sy_.reserve(max_points);
  group_points_.reserve(max_points);
  reconfigure(config);
}

void Detector::reconfigure(const DetectionConfig& config) {
  config_ = config;
  PersonSplitParams p;
  p.tolerance = config.person_split_tolerance;
  p.max_width = config.person_max_width;
  p.min_across = config.person_min_across;
  p.min_height = config.person_min_height;
  p.max_height = config.person_max_height;
  p.max_bottom = config.person_max_bottom;
  p.min_points = static_cast<std::uint32_t>(std::max(1, config.min_cluster_points));
  splitter_.configure(p);
}

void Detector::summarise(const PointCloud& pts) noexcept {
  const auto& clusters = clusterer_.clusters();
  const auto& idx = clusterer_.indices();
  const std::size_t nc = clusters.size();
  info_.resize(nc);
  const auto max_pts = static_cast<std::uint32_t>(std::max(1, config_.max_cluster_points));
  const bool side_columns = config_.fragment_min_z > 0.0 && config_.side_column_width > 0.0;
  const auto min_z = static_cast<float>(config_.fragment_min_z);
  for (std::size_t c = 0; c < nc; ++c) {
    const ClusterRange& r = clusters[c];
    ClusterInfo& ci = info_[c];
    double sx = 0, sy = 0;
    ci.x0 = ci.x1 = pts.x[idx[r.begin]];
    ci.y0 = ci.y1 = pts.y[idx[r.begin]];
    ci.z0 = ci.z1 = pts.z[idx[r.begin]];
    for (std::uint32_t k = r.begin; k < r.end; ++k) {
      const std::uint32_t p = idx[k];
      sx += pts.x[p];
      sy += pts.y[p];
      ci.x0 = std::min(ci.x0, pts.x[p]);
      ci.x1 = std::max(ci.x1, pts.x[p]);
      ci.y0 = std::min(ci.y0, pts.y[p]);
      ci.y1 = std::max(ci.y1, pts.y[p]);
      ci.z0 = std::min(ci.z0, pts.z[p]);
      ci.z1 = std::max(ci.z1, pts.z[p]);
    }
    ci.n = r.size();
    ci.cx = sx / r.size();
    ci.cy = sy / r.size();
    ci.usable = std::isfinite(ci.cx) && std::isfinite(ci.cy) && std::isfinite(ci.z0) && std::isfinite(ci.z1);
    ci.huge = r.size() > max_pts;
    // Range and bearing interval of the extent, from its corners (an
    // over-estimate for a diagonal cluster, which only widens the overlap test).
    ci.bearing = std::atan2(ci.cy, ci.cx);
    const double cb = std::cos(ci.bearing), sb = std::sin(ci.bearing);
    ci.b_lo = 1e300;
    ci.b_hi = -1e300;
    for (int k = 0; k < 4; ++k) {
      const double x = (k & 1) != 0 ? ci.x1 : ci.x0, y = (k & 2) != 0 ? ci.y1 : ci.y0;
      const double b = std::atan2(-x * sb + y * cb, x * cb + y * sb);  // relative to the centroid's bearing
      ci.b_lo = std::min(ci.b_lo, b);
      ci.b_hi = std::max(ci.b_hi, b);
    }
    // Nearest point of the extent to the sensor (0 when the sensor is above it).
    const double nx = std::clamp(0.0, static_cast<double>(ci.x0), static_cast<double>(ci.x1));
    const double ny = std::clamp(0.0, static_cast<double>(ci.y0), static_cast<double>(ci.y1));
    ci.r_near = rt::norm2d(nx, ny);
    // Across the line of sight: the spread of the points below fragment_min_z
    // (one column down a side seen at a grazing angle) and of those above;
    // along it, the spread of all (a face turned to the sensor is shallow).
    // Only the side-column joining reads them: no second pass without it.
    ci.z0_high = ci.z1;
    ci.low_across = ci.high_across = ci.depth = 0.0;
    if (!side_columns) continue;
    double lo_a = 1e300, lo_b = -1e300, hi_a = 1e300, hi_b = -1e300, d_a = 1e300, d_b = -1e300;
    for (std::uint32_t k = r.begin; k < r.end; ++k) {
      const std::uint32_t p = idx[k];
      const double a = -pts.x[p] * sb + pts.y[p] * cb, d = pts.x[p] * cb + pts.y[p] * sb;
      d_a = std::min(d_a, d);
      d_b = std::max(d_b, d);
      if (pts.z[p] >= min_z) {
        ci.z0_high = std::min(ci.z0_high, pts.z[p]);
        hi_a = std::min(hi_a, a);
        hi_b = std::max(hi_b, a);
      } else {
        lo_a = std::min(lo_a, a);
        lo_b = std::max(lo_b, a);
      }
    }
    ci.low_across = lo_b >= lo_a ? lo_b - lo_a : 0.0;
    ci.high_across = hi_b >= hi_a ? hi_b - hi_a : 0.0;
    ci.depth = d_b - d_a;
  }
}

double Detector::join_gap_limit(const ClusterInfo& f, float bottom) const noexcept {
  // Two adjacent beams (Δθ apart) hit a horizontal surface at the fragment's
  // bottom, seen at ground range ρ, Δρ ≈ (ρ² + Δh²) / Δh · Δθ apart; allow 1.5 of that.
  const double spacing = view_.beam_gap(f.r_near, static_cast<double>(bottom));
  return spacing > 0.0 ? std::min(config_.fragment_max_gap, 1.5 * spacing) : config_.fragment_max_gap;
}

void Detector::unite(std::uint32_t a, std::uint32_t b) noexcept {
  a = root(a);
  b = root(b);
  if (a != b) parent_[std::max(a, b)] = std::min(a, b);
}

void Detector::join_fragments() noexcept {
  const std::size_t nc = info_.size();
  parent_.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) parent_[c] = static_cast<std::uint32_t>(c);
  for (std::size_t f = 0; f < nc && config_.fragment_min_z > 0.0; ++f) {
    const ClusterInfo& fi = info_[f];
    if (!fi.usable || fi.huge) continue;
    // Elevated (nothing below fragment_min_z), or a roof line held down by
    // one column of a side seen at a grazing angle.
    const bool elevated = fi.z0 >= config_.fragment_min_z;
    const bool side_column = !elevated && config_.side_column_width > 0.0 && fi.z1 >= config_.fragment_min_z &&
                             fi.low_across <= config_.side_column_width && fi.high_across >= config_.side_roof_width;
    if (!elevated && !side_column) continue;
    const float bottom = elevated ? fi.z0 : fi.z0_high;
    const double limit = join_gap_limit(fi, bottom);
    double best = 1e300;
    std::int64_t best_s = -1;
    for (std::size_t s = 0; s < nc; ++s) {
      const ClusterInfo& si = info_[s];
      if (s == f || !si.usable || si.r_near >= fi.r_near) continue;  // the support is nearer to the sensor
      if (si.z1 + config_.fragment_z_tolerance < bottom) continue;   // and reaches up to the fragment
      if (side_column && si.depth > config_.side_support_depth)
        continue;  // and, for a side column's, is a face turned to the sensor
      // The ground gap between the two extents (0 when they overlap).
      const double gx = std::max({0.0, static_cast<double>(si.x0 - fi.x1), static_cast<double>(fi.x0 - si.x1)});
      const double gy = std::max({0.0, static_cast<double>(si.y0 - fi.y1), static_cast<double>(fi.y0 - si.y1)});
      const double gap = rt::norm2d(gx, gy);
      if (gap > limit || gap >= best) continue;
      // Bearing intervals overlap (both relative to the fragment's bearing).
      const double off = wrap_angle(si.bearing - fi.bearing);
      if (off + si.b_hi < fi.b_lo || off + si.b_lo > fi.b_hi) continue;
      best = gap;
      best_s = static_cast<std::int64_t>(s);
    }
    if (best_s >= 0) unite(static_cast<std::uint32_t>(f), static_cast<std::uint32_t>(best_s));
  }
  for (std::size_t c = 0; c < nc; ++c) parent_[c] = root(static_cast<std::uint32_t>(c));
}

std::uint32_t Detector::root(std::uint32_t c) noexcept {
  while (parent_[c] != c) {
    parent_[c] = parent_[parent_[c]];
    c = parent_[c];
  }
  return c;
}

void Detector::detect(const PointCloud& pts, const std::vector<TrackHint>& hints, std::vector<Detection>& out,
                      DetectorStats& stats) noexcept {
  out.clear();
  stats = {};
  clusterer_.cluster(pts, config_.cluster_tolerance, static_cast<std::uint32_t>(std::max(1, config_.min_cluster_points)),
                     static_cast<float>(config_.cluster_z_weight));
  const std::size_t nc = clusterer_.clusters().size();
  stats.clusters = static_cast<std::uint32_t>(nc);
  summarise(pts);
  for (const ClusterInfo& ci : info_) {
    if (!ci.huge) continue;
    ++stats.huge_clusters;
    if (config_.drop_huge_clusters) ++stats.dropped_huge;
  }
  // Elevated fragments (roof scan lines of a far vehicle) join the cluster
  // in front of them: the groups are the objects from here on.
  join_fragments();
  // Group summaries, kept at each group's root (the group's smallest cluster index).
  owner_.assign(nc, -1);
  next_.assign(nc, -1);
  group_head_.assign(nc, -1);
  for (std::size_t c = nc; c-- > 0;) {  // descending, so every list runs in cluster order
    const std::uint32_t r = parent_[c];
    next_[c] = group_head_[r];
    group_head_[r] = static_cast<std::int32_t>(c);
  }
  for (std::size_t r = 0; r < nc; ++r) {
    if (parent_[r] != r) continue;
    ClusterInfo& g = info_[r];  // the root's summary becomes the group's
    if (next_[r] < 0) {
      if (!g.usable || (g.huge && config_.drop_huge_clusters)) owner_[r] = -2;  // no box from it / dropped
      continue;
    }
    double sx = g.cx * g.n, sy = g.cy * g.n;
    std::uint32_t n = g.n;
    for (std::int32_t c = next_[r]; c >= 0; c = next_[static_cast<std::size_t>(c)]) {
      const ClusterInfo& ci = info_[static_cast<std::size_t>(c)];
      sx += ci.cx * ci.n;
      sy += ci.cy * ci.n;
      n += ci.n;
      g.x0 = std::min(g.x0, ci.x0);
      g.x1 = std::max(g.x1, ci.x1);
      g.y0 = std::min(g.y0, ci.y0);
      g.y1 = std::max(g.y1, ci.y1);
    }
    g.cx = sx / n;
    g.cy = sy / n;
    g.n = n;
  }
  // Merging (paper): the predicted box (grown by merge_margin) containing the
  // group's centroid; the nearest centre when boxes overlap, so two close
  // tracks keep their own clusters. A cluster merely touching the box is
  // taken only when it is a fragment: a whole neighbour (parked cars 0.65 m
  // apart) would grow one box over the whole row.
  const std::size_t nh = std::min(hints.size(), head_.capacity());
  head_.assign(nh, -1);
  claim_shared_groups(hints);
  claim_by_boxes(pts, hints);
  for (std::size_t r = 0; r < nc; ++r) {
    if (parent_[r] != r || owner_[r] < -1) continue;  // no box, or shared out by claims
    const ClusterInfo& g = info_[r];
    const Box2 extent = extent_of(g.x0, g.x1, g.y0, g.y1);
    double best = 1e300;
    const double g_radius = 0.5 * rt::norm2d(extent.l, extent.w);
    const double reach_margin =
        std::max({config_.fragment_merge_margin, config_.in_line_merge_margin, config_.standing_join_gap}) + config_.merge_margin;
    for (std::size_t h = 0; h < nh; ++h) {
      const Box2& b = hints[h].box;
      // Far from this track: none of the tests below can hold (they reach at
      // most the larger of box and reach, plus the margins, plus the group).
      const Box2& rb = hints[h].reach.l > 0.0 ? hints[h].reach : b;
      const double track_radius = 0.5 * rt::norm2d(std::max(b.l, rb.l), std::max(b.w, rb.w)) + reach_margin;
      const double dcx = b.x - g.cx, dcy = b.y - g.cy;
      if (dcx * dcx + dcy * dcy > (track_radius + g_radius) * (track_radius + g_radius)) continue;
      if (!joins(g, extent, hints[h])) continue;
      const double d2 = dcx * dcx + dcy * dcy;
      if (d2 < best) {
        best = d2;
        owner_[r] = static_cast<std::int32_t>(h);
      }
    }
  }
  hint_next_.assign(nc, -1);
  for (std::size_t c = nc; c-- > 0;) {
    const std::int32_t h = owner_[parent_[c]];
    if (h < 0) continue;
    hint_next_[c] = head_[static_cast<std::size_t>(h)];
    head_[static_cast<std::size_t>(h)] = static_cast<std::int32_t>(c);
  }
  hold_points(pts, hints);
  // One detection per predicted box with clusters (A_a), its share of a
  // shared group and the points its box holds included ...
  for (std::size_t h = 0; h < nh && out.size() < max_detections_; ++h) {
    if (head_[h] < 0 && claim_[h] < 0 && held_head_[h] < 0) continue;
    points_.clear();
    carved_.clear();
    std::uint32_t members = 0;
    for (std::int32_t c = head_[h]; c >= 0; c = hint_next_[static_cast<std::size_t>(c)], ++members) {
      const std::size_t start = points_.size();
      add_unheld_points(static_cast<std::uint32_t>(c));
      carve(pts, hints[h], info_[parent_[static_cast<std::size_t>(c)]], start);
    }
    if (held_head_[h] >= 0) {
      for (std::int32_t p = held_head_[h]; p >= 0; p = held_next_[static_cast<std::size_t>(p)])
        points_.push_back(static_cast<std::uint32_t>(p));
      ++members;
    }
    if (claim_[h] >= 0) {
      add_claimed_share(pts, hints, h);
      ++members;
      ++stats.shared;
    }
    if (points_.empty()) continue;
    emit(pts, &hints[h], static_cast<std::int32_t>(h), members, out, stats);
    ++stats.merged;
    if (carved_.size() >= static_cast<std::size_t>(std::max(1, config_.min_cluster_points)) && out.size() < max_detections_) {
      points_.swap(carved_);
      Detection rest;
      fit(pts, nullptr, 1, rest);
      rest.carved = true;
      out.push_back(rest);
    }
  }
  // ... and one per remaining group.
  for (std::size_t r = 0; r < nc && out.size() < max_detections_; ++r) {
    if (parent_[r] != r || owner_[r] != -1) continue;
    points_.clear();
    std::uint32_t members = 0;
    for (std::int32_t c = group_head_[r]; c >= 0; c = next_[static_cast<std::size_t>(c)], ++members) {
      add_unheld_points(static_cast<std::uint32_t>(c));
    }
    if (points_.size() < static_cast<std::size_t>(std::max(1, config_.min_cluster_points)))
      continue;  // held by standing vehicles
    emit(pts, nullptr, -1, members, out, stats);
  }
  stats.detections = static_cast<std::uint32_t>(out.size());
}

// Whether a group belongs to a track: its centroid inside the predicted box
// (paper), or it reaches the track in one of the ways below.
bool Detector::joins(const ClusterInfo& g, const Box2& extent, const TrackHint& hint) const noexcept {
  const Box2& b = hint.box;
  // A fragment (a group with a quarter of the track's points or fewer: a
  // roof line or a side's column of a vehicle partly outside its
  // predicted box) also merges when it touches the track's reach: the
  // box at least as long as its last measurement and fragment_merge_margin
  // longer at each end. A vehicle coming into view grows along its length
  // faster than its size estimate; across it nothing grows, so a cyclist
  // in the next lane stays apart.
  const bool fragment = g.n * 4 <= hint.num_points;
  Box2 reach = (hint.reach.l > 0.0 ? hint.reach : b);
  // A whole group overlapping the reach itself, in line with a moving
  // track (its centroid within the track's width), belongs to the track
  // too: the front face of a truck whose grid still lags its measured
  // length. Not for a standing track, whose heading the box alone may
  // have wrong, nor for a neighbour beside it (parked cars 0.65 m apart),
  // nor for anything much larger than the track (in_line_max_points_ratio:
  // a car a pedestrian walks to; a truck coming closer gains points).
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double lateral = std::abs(-(g.cx - b.x) * s + (g.cy - b.y) * c);
  const bool in_line = hint.moving && g.n <= config_.in_line_max_points_ratio * hint.num_points && lateral <= 0.5 * b.w;
  // Reach grown along the heading: a fragment by fragment_merge_margin,
  // a group in line by in_line_merge_margin (the rear wheel of a bicycle
  // riding away behind its rider, the rear of a truck whose side is cut
  // into pieces).
  reach.l += 2.0 * (fragment ? config_.fragment_merge_margin : (in_line ? config_.in_line_merge_margin : 0.0));
  bool touches = (fragment || in_line) && boxes_overlap(reach, extent, 0.0);
  // The other part of a standing vehicle: in line, near its end, and no
  // longer than one vehicle together with it.
  if (!touches && hint.standing && !hint.cylinder && config_.standing_join_gap > 0.0 && lateral <= 0.5 * b.w) {
    double lo = -0.5 * b.l, hi = 0.5 * b.l;
    for (const double px : {extent.x - 0.5 * extent.l, extent.x + 0.5 * extent.l})
      for (const double py : {extent.y - 0.5 * extent.w, extent.y + 0.5 * extent.w}) {
        const double a = (px - b.x) * c + (py - b.y) * s;
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
    Box2 grown = b;
    grown.l += 2.0 * config_.standing_join_gap;
    touches = hi - lo <= config_.standing_join_length && boxes_overlap(grown, extent, 0.0);
  }
  return touches || inside_box(b, config_.merge_margin, g.cx, g.cy);
}

void Detector::carve(const PointCloud& pts, const TrackHint& hint, const ClusterInfo& group, std::size_t start) noexcept {
  // A standing vehicle does not grow: of a group merged into it for lying
  // inside its box, the points beyond its settled box (by more than
  // carve_margin) are someone else's -- a pedestrian walking past a parked
  // truck closer than the clustering tolerance. They are handed back as a
  // detection of their own (carved_), so the truck keeps its size and the
  // pedestrian its track. A group that joined from outside the box (the other
  // part of a standing vehicle, a fragment) is kept whole.
  const double m = config_.carve_margin;
  if (!carves(hint) || !inside_box(hint.box, config_.merge_margin, group.cx, group.cy)) return;
  std::size_t kept = start;
  for (std::size_t k = start; k < points_.size(); ++k) {
    const std::uint32_t p = points_[k];
    if (inside_box(hint.box, m, pts.x[p], pts.y[p])) {
      points_[kept++] = p;
    } else {
      carved_.push_back(p);
    }
  }
  points_.resize(kept);
}

bool Detector::carves(const TrackHint& hint) const noexcept {
  return config_.carve_margin > 0.0 && hint.standing && hint.settled && !hint.cylinder;
}

bool Detector::holds(const TrackHint& hint) const noexcept { return carves(hint) && hint.vehicle; }

void Detector::hold_points(const PointCloud& pts, const std::vector<TrackHint>& hints) noexcept {
  // A standing vehicle keeps the points inside its settled box (grown by
  // carve_margin), whichever group they fell into: a car manoeuvring into
  // the slot beside it, 0.6 m away, clusters with it, and the group would
  // otherwise go to the mover, grow its box over both and delete the parked
  // car as its fragment. The counterpart of carve(): a standing vehicle
  // neither grows beyond its box nor loses what lies inside it.
  const std::size_t nh = head_.size(), nc = info_.size();
  held_head_.assign(nh, -1);
  holders_.clear();
  for (std::size_t h = 0; h < nh; ++h) {
    if (holds(hints[h])) holders_.push_back(static_cast<std::uint32_t>(h));
  }
  if (holders_.empty()) return;  // add_unheld_points() then takes every point without a lookup
  // Point ids come from the clusterer, which keeps at most the reserved
  // max_points: sizing to that bound never reallocates.
  const std::size_t np = std::min(pts.size(), held_by_.capacity());
  held_by_.assign(np, -1);
  held_next_.assign(np, -1);
  const double m = config_.carve_margin;
  const auto& clusters = clusterer_.clusters();
  const auto& idx = clusterer_.indices();
  for (std::size_t r = 0; r < nc; ++r) {
    if (parent_[r] != r || owner_[r] < -1) continue;                                    // no box, or shared out by claims
    if (owner_[r] >= 0 && holds(hints[static_cast<std::size_t>(owner_[r])])) continue;  // a holder's own group: carve()
    const ClusterInfo& g = info_[r];
    const Box2 extent = extent_of(g.x0, g.x1, g.y0, g.y1);
    for (const std::uint32_t s : holders_) {
      if (static_cast<std::int32_t>(s) == owner_[r] || !boxes_overlap(hints[s].box, extent, m)) continue;
      for (std::int32_t c = group_head_[r]; c >= 0; c = next_[static_cast<std::size_t>(c)]) {
        const ClusterRange& cr = clusters[static_cast<std::size_t>(c)];
        for (std::uint32_t k = cr.begin; k < cr.end; ++k) {
          const std::uint32_t p = idx[k];
          if (held_by_[p] >= 0 || !inside_box(hints[s].box, m, pts.x[p], pts.y[p])) continue;
          held_by_[p] = static_cast<std::int32_t>(s);
          held_next_[p] = held_head_[s];
          held_head_[s] = static_cast<std::int32_t>(p);
        }
      }
    }
  }
}

void Detector::add_unheld_points(std::uint32_t c) noexcept {
  const ClusterRange& r = clusterer_.clusters()[c];
  const auto& idx = clusterer_.indices();
  const bool any_held = !holders_.empty();
  for (std::uint32_t k = r.begin; k < r.end; ++k) {
    if (!any_held || held_by_[idx[k]] < 0) points_.push_back(idx[k]);
  }
}

// Two tracks moving alike (velocities within split_same_motion) and lying
// one behind the other along that motion are the two ends of one body (a
// cyclist tracked twice), not two people side by side.
bool Detector::one_body(const TrackHint& a, const TrackHint& b) const noexcept {
  const RelativeMotion r = relative_motion({a.box.x, a.box.y, a.vx, a.vy}, {b.box.x, b.box.y, b.vx, b.vy});
  return r.speed >= config_.split_same_motion && r.dv < config_.split_same_motion && r.along > r.lateral;
}

void Detector::claim_shared_groups(const std::vector<TrackHint>& hints) noexcept {
  // Two or more pedestrian tracks whose predicted centres fall inside one
  // group's extent: people walking side by side, clustered together. The
  // group is shared out point by point, each point to the nearest predicted
  // centre, so each track keeps its own measurement instead of one track
  // taking the pair and the other coasting away (the project's addition; the
  // paper only merges). Centres closer than split_min_separation are one
  // person (a duplicate track), not two: the one with more points claims.
  const std::size_t nc = info_.size(), nh = head_.size();
  claim_.assign(nh, -1);
  claim_box_.assign(nh, 0);
  claims_.assign(nc, 0);
  if (config_.split_min_separation <= 0.0) return;
  for (std::size_t h = 0; h < nh; ++h) {
    const TrackHint& th = hints[h];
    if (!th.cylinder || th.num_points == 0) continue;
    for (std::size_t r = 0; r < nc; ++r) {
      if (parent_[r] != r || owner_[r] == -2) continue;
      const ClusterInfo& g = info_[r];
      const float m = static_cast<float>(config_.merge_margin);
      if (th.box.x < g.x0 - m || th.box.x > g.x1 + m || th.box.y < g.y0 - m || th.box.y > g.y1 + m) continue;
      claim_[h] = static_cast<std::int32_t>(r);
      break;
    }
  }
  const double sep2 = config_.split_min_separation * config_.split_min_separation;
  for (std::size_t h = 0; h < nh; ++h) {
    if (claim_[h] < 0) continue;
    for (std::size_t o = 0; o < h; ++o) {  // a duplicate of an earlier claimant: the stronger one stays
      if (claim_[o] != claim_[h]) continue;
      const double dx = hints[h].box.x - hints[o].box.x, dy = hints[h].box.y - hints[o].box.y;
      if (dx * dx + dy * dy >= sep2 && !one_body(hints[h], hints[o])) continue;
      if (hints[h].num_points > hints[o].num_points) {
        claim_[o] = -1;
      } else {
        claim_[h] = -1;
        break;
      }
    }
  }
  for (std::size_t h = 0; h < nh; ++h) {
    if (claim_[h] >= 0) ++claims_[static_cast<std::size_t>(claim_[h])];
  }
  for (std::size_t h = 0; h < nh; ++h) {
    if (claim_[h] >= 0 && claims_[static_cast<std::size_t>(claim_[h])] < 2) claim_[h] = -1;
  }
  for (std::size_t r = 0; r < nc; ++r) {
    if (claims_[r] >= 2) owner_[r] = -3;
  }
}

Detector::BoxFrame::BoxFrame(const Box2& b, double m) noexcept
    : x(b.x), y(b.y), c(std::cos(b.yaw)), s(std::sin(b.yaw)), inv_hl(1.0 / (0.5 * b.l + m)), inv_hw(1.0 / (0.5 * b.w + m)) {}

double Detector::BoxFrame::depth(double px, double py) const noexcept {
  const double dx = px - x, dy = py - y;
  return std::max(std::abs(dx * c + dy * s) * inv_hl, std::abs(-dx * s + dy * c) * inv_hw);
}

double Detector::BoxFrame::distance2(double px, double py) const noexcept {
  const double dx = px - x, dy = py - y;
  return dx * dx + dy * dy;
}

void Detector::claim_by_boxes(const PointCloud& pts, const std::vector<TrackHint>& hints) noexcept {
  // A group reaching into the predicted boxes of two or more tracks of known
  // size, with share_min_points in each: two objects closer than the
  // clustering tolerance. Boxes that overlap each other are one object
  // tracked twice (a fragment's track inside a vehicle's), and tracks moving
  // alike one behind the other are one body: those do not share.
  if (config_.share_min_points <= 0) return;
  const std::size_t nc = info_.size(), nh = head_.size();
  const double m = config_.merge_margin;
  const auto& clusters = clusterer_.clusters();
  const auto& idx = clusterer_.indices();
  const auto min_points = static_cast<std::uint32_t>(config_.share_min_points);
  for (std::size_t r = 0; r < nc; ++r) {
    if (parent_[r] != r || owner_[r] < -1) continue;  // no box, or shared already
    const ClusterInfo& g = info_[r];
    if (g.n < 2 * min_points) continue;
    const Box2 extent = extent_of(g.x0, g.x1, g.y0, g.y1);
    const double g_radius = 0.5 * rt::norm2d(extent.l, extent.w) + 1.5 * m;  // with the hint's 1.5 m below: > 2 sqrt(2) m
    rivals_.clear();
    for (std::size_t h = 0; h < nh; ++h) {
      const TrackHint& th = hints[h];
      if (claim_[h] >= 0 || !th.settled || th.num_points == 0) continue;
      const double reach = 0.5 * rt::norm2d(th.box.l, th.box.w) + 1.5 * m + g_radius;  // beyond: no overlap (the cheap test first)
      const double dcx = th.box.x - extent.x, dcy = th.box.y - extent.y;
      if (dcx * dcx + dcy * dcy > reach * reach || !boxes_overlap(th.box, extent, m)) continue;
      const BoxFrame f(th.box, m);
      std::uint32_t inside = 0;
      for (std::int32_t c = group_head_[r]; c >= 0 && inside < min_points; c = next_[static_cast<std::size_t>(c)]) {
        const ClusterRange& cr = clusters[static_cast<std::size_t>(c)];
        for (std::uint32_t k = cr.begin; k < cr.end && inside < min_points; ++k) {
          const std::uint32_t p = idx[k];
          if (f.depth(pts.x[p], pts.y[p]) <= 1.0) ++inside;
        }
      }
      if (inside >= min_points) rivals_.push_back(static_cast<std::uint32_t>(h));
    }
    if (rivals_.size() < 2) continue;
    bool apart = true;
    for (std::size_t a = 0; a < rivals_.size() && apart; ++a) {
      for (std::size_t b = 0; b < a && apart; ++b) {
        const TrackHint& ha = hints[rivals_[a]];
        const TrackHint& hb = hints[rivals_[b]];
        apart = !boxes_overlap(ha.box, hb.box, 0.0) && !one_body(ha, hb);
      }
    }
    if (!apart) continue;
    for (const std::uint32_t h : rivals_) {
      claim_[h] = static_cast<std::int32_t>(r);
      claim_box_[h] = 1;
    }
    claims_[r] = static_cast<std::uint32_t>(rivals_.size());
    owner_[r] = -3;
  }
}

void Detector::add_claimed_share(const PointCloud& pts, const std::vector<TrackHint>& hints, std::size_t h) noexcept {
  // Each point of the group goes to the claimant that scores it lowest: by
  // boxes (claim_by_boxes) how deep it lies in each box, by centres
  // (pedestrians side by side, claim_shared_groups) its squared distance to
  // each predicted centre. This claimant's frame first, then its rivals'.
  const auto r = static_cast<std::uint32_t>(claim_[h]);
  const bool by_boxes = claim_box_[h] != 0;
  rival_frames_.clear();
  rival_frames_.emplace_back(hints[h].box, config_.merge_margin);
  for (std::size_t o = 0; o < claim_.size(); ++o) {
    if (o != h && claim_[o] == claim_[h]) rival_frames_.emplace_back(hints[o].box, config_.merge_margin);
  }
  const auto score = [by_boxes](const BoxFrame& f, double x, double y) { return by_boxes ? f.depth(x, y) : f.distance2(x, y); };
  const auto& clusters = clusterer_.clusters();
  const auto& idx = clusterer_.indices();
  for (std::int32_t c = group_head_[r]; c >= 0; c = next_[static_cast<std::size_t>(c)]) {
    const ClusterRange& cr = clusters[static_cast<std::size_t>(c)];
    for (std::uint32_t k = cr.begin; k < cr.end; ++k) {
      const std::uint32_t p = idx[k];
      const double mine = score(rival_frames_[0], pts.x[p], pts.y[p]);
      bool keep = true;
      for (std::size_t i = 1; i < rival_frames_.size() && keep; ++i) keep = !(score(rival_frames_[i], pts.x[p], pts.y[p]) < mine);
      if (keep) points_.push_back(p);
    }
  }
}

std::size_t Detector::emit(const PointCloud& pts, const TrackHint* hint, std::int32_t track, std::uint32_t members,
                           std::vector<Detection>& out, DetectorStats& stats) noexcept {
  const std::size_t people = hint != nullptr && hint->vehicle ? 0 : splitter_.split(pts, points_, view_);
  if (people < 2) {
    Detection det;
    det.track = track;
    fit(pts, hint, members, det);
    out.push_back(det);
    return 1;
  }
  ++stats.person_groups;
  group_points_.swap(points_);
  // The part nearest the predicted centre keeps the track.
  std::size_t keeper = people;
  if (hint != nullptr) {
    double best = 1e300;
    for (std::size_t q = 0; q < people; ++q) {
      double sx = 0.0, sy = 0.0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < group_points_.size(); ++k) {
        if (splitter_.part_of(k) != q) continue;
        sx += pts.x[group_points_[k]];
        sy += pts.y[group_points_[k]];
        ++n;
      }
      const double dx = sx / static_cast<double>(n) - hint->box.x, dy = sy / static_cast<double>(n) - hint->box.y;
      if (dx * dx + dy * dy < best) {
        best = dx * dx + dy * dy;
        keeper = q;
      }
    }
  }
  std::size_t added = 0;
  for (std::size_t q = 0; q < people && out.size() < max_detections_; ++q) {
    points_.clear();
    for (std::size_t k = 0; k < group_points_.size(); ++k) {
      if (splitter_.part_of(k) == q) points_.push_back(group_points_[k]);
    }
    Detection det;
    const bool keeps = q == keeper;
    det.track = keeps ? track : -1;
    fit(pts, keeps && hint != nullptr && hint->cylinder ? hint : nullptr, 1, det);
    out.push_back(det);
    ++added;
  }
  points_.swap(group_points_);
  return added;
}

void Detector::fit(const PointCloud& pts, const TrackHint* hint, std::uint32_t num_clusters, Detection& det) noexcept {
  // Gather the points relative to their centroid (float precision near the box).
  double sx = 0, sy = 0, st = 0;
  float zmax = 0.0F;
  for (const std::uint32_t p : points_) {
    sx += pts.x[p];
    sy += pts.y[p];
    st += pts.t_offset_ns.size() > p ? pts.t_offset_ns[p] : 0U;
    zmax = std::max(zmax, pts.z[p]);
  }
  const auto n = static_cast<std::uint32_t>(points_.size());
  if (n == 0) return;
  const double cx = sx / n, cy = sy / n;
  gx_.clear();
  gy_.clear();
  for (const std::uint32_t p : points_) {
    gx_.push_back(static_cast<float>(pts.x[p] - cx));
    gy_.push_back(static_cast<float>(pts.y[p] - cy));
  }
  det.num_points = n;
  det.num_clusters = num_clusters;
  if (hint == nullptr && config_.radial_line_width > 0.0) {
    // Footprint along and across the line of sight through the centroid.
    const double r = rt::norm2d(cx, cy);
    const double ux = r > 1e-6 ? cx / r : 1.0, uy = r > 1e-6 ? cy / r : 0.0;
    double a0 = 1e300, a1 = -1e300, c0 = 1e300, c1 = -1e300;
    for (std::size_t k = 0; k < gx_.size(); ++k) {
      const double a = gx_[k] * ux + gy_[k] * uy, c = -gx_[k] * uy + gy_[k] * ux;
      a0 = std::min(a0, a);
      a1 = std::max(a1, a);
      c0 = std::min(c0, c);
      c1 = std::max(c1, c);
    }
    const double along = a1 - a0, across = c1 - c0;
    det.radial_line = across <= config_.radial_line_width && along >= config_.radial_line_length && along >= 3.0 * across;
  }
  det.height = zmax;
  det.t_offset_s = st / n * 1e-9;
  det.huge = n > static_cast<std::uint32_t>(std::max(1, config_.max_cluster_points));
  // Strided subsample for the search over θ when the cluster is large.
  const float* fx = gx_.data();
  const float* fy = gy_.data();
  std::size_t nfit = n;
  const auto cap = static_cast<std::size_t>(std::max(10, config_.fit_max_points));
  if (n > cap) {
    sx_.clear();
    sy_.clear();
    const double stride = static_cast<double>(n) / static_cast<double>(cap);
    for (std::size_t k = 0; k < cap; ++k) {
      const auto i = static_cast<std::size_t>(static_cast<double>(k) * stride);
      sx_.push_back(gx_[i]);
      sy_.push_back(gy_[i]);
    }
    fx = sx_.data();
    fy = sy_.data();
    nfit = cap;
  }
  const Box2 aabb = box_at_yaw(gx_.data(), gy_.data(), n, cx, cy, 0.0);
  // Square-equivalent circle diameter of the footprint. A thin line (the
  // rear of a car seen straight on) has a small area but is no pedestrian:
  // its longer side must also stay within 1.25 d_min (the project's addition).
  const double d_eq = 2.0 * std::sqrt(aabb.l * aabb.w / kPi);
  const bool small = d_eq < config_.d_min && std::max(aabb.l, aabb.w) < 1.25 * config_.d_min;
  if ((hint != nullptr && hint->cylinder) || small) {
    det.cylinder = true;
    det.box = fit_cylinder(gx_.data(), gy_.data(), n, cx, cy, hint != nullptr ? hint->box.yaw : 0.0);
    return;
  }
  LShapeParams p;
  p.step = config_.lshape_step_deg * kDeg;
  p.d0 = config_.closeness_d0;
  p.coarse_factor = config_.lshape_coarse_factor;
  if (hint != nullptr) {
    // θ_track ± Δθ; l stays along the track's heading (no swap, no flip).
    p.theta_min = hint->box.yaw - config_.delta_theta_deg * kDeg;
    p.theta_max = hint->box.yaw + config_.delta_theta_deg * kDeg;
    det.box = fit_lshape(fx, fy, nfit, gx_.data(), gy_.data(), n, cx, cy, p);
    return;
  }
  // New object: θ ∈ [0°, 90°) with w <= l, so yaw ∈ [0°, 180°).
  p.theta_min = 0.0;
  p.theta_max = 0.5 * kPi - 0.5 * p.step;
  Box2 b = fit_lshape(fx, fy, nfit, gx_.data(), gy_.data(), n, cx, cy, p);
  if (b.l < b.w) {
    std::swap(b.l, b.w);
    b.yaw += 0.5 * kPi;
  }
  det.box = b;
}

}  // namespace rt
