#include "detect/detector.hpp"

#include <algorithm>
#include <cmath>

namespace rt {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

bool inside_box(const Box2& b, double margin, double x, double y) noexcept {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double dx = x - b.x, dy = y - b.y;
  const double u = dx * c + dy * s, v = -dx * s + dy * c;
  return std::abs(u) <= 0.5 * b.l + margin && std::abs(v) <= 0.5 * b.w + margin;
}
}  // namespace

Detector::Detector(const DetectionConfig& config, std::size_t max_points, std::size_t max_detections)
    : config_(config), max_detections_(max_detections) {
  clusterer_.reserve(max_points);
  cx_.reserve(max_points);
  cy_.reserve(max_points);
  owner_.reserve(max_points);
  next_.reserve(max_points);
  head_.reserve(max_detections);
  members_.reserve(max_points);
  gx_.reserve(max_points);
  gy_.reserve(max_points);
  sx_.reserve(max_points);
  sy_.reserve(max_points);
}

void Detector::detect(const PointCloud& pts, const std::vector<TrackHint>& hints, std::vector<Detection>& out,
                      DetectorStats& stats) noexcept {
  out.clear();
  stats = {};
  clusterer_.cluster(pts, config_.cluster_tolerance, static_cast<std::uint32_t>(std::max(1, config_.min_cluster_points)),
                     static_cast<float>(config_.cluster_z_weight));
  const auto& clusters = clusterer_.clusters();
  const auto& idx = clusterer_.indices();
  const std::size_t nc = clusters.size();
  stats.clusters = static_cast<std::uint32_t>(nc);
  cx_.resize(nc);
  cy_.resize(nc);
  owner_.assign(nc, -1);
  next_.assign(nc, -1);
  const std::size_t nh = std::min(hints.size(), head_.capacity());
  head_.assign(nh, -1);
  const auto max_pts = static_cast<std::uint32_t>(std::max(1, config_.max_cluster_points));
  for (std::size_t c = 0; c < nc; ++c) {
    const ClusterRange& r = clusters[c];
    double sx = 0, sy = 0;
    float x0 = pts.x[idx[r.begin]], x1 = x0, y0 = pts.y[idx[r.begin]], y1 = y0;
    for (std::uint32_t k = r.begin; k < r.end; ++k) {
      sx += pts.x[idx[k]];
      sy += pts.y[idx[k]];
      x0 = std::min(x0, pts.x[idx[k]]);
      x1 = std::max(x1, pts.x[idx[k]]);
      y0 = std::min(y0, pts.y[idx[k]]);
      y1 = std::max(y1, pts.y[idx[k]]);
    }
    cx_[c] = sx / r.size();
    cy_[c] = sy / r.size();
    if (!std::isfinite(cx_[c]) || !std::isfinite(cy_[c])) {  // a non-finite point: no box from it
      owner_[c] = -2;
      continue;
    }
    // The cluster's extent: a fragment (one roof scan line of a far truck,
    // metres from the next) whose centroid falls just outside the predicted
    // box still touches it.
    const Box2 extent{0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0, static_cast<double>(x1 - x0), static_cast<double>(y1 - y0)};
    if (r.size() > max_pts) {
      ++stats.huge_clusters;
      if (config_.drop_huge_clusters) {
        owner_[c] = -2;  // dropped
        ++stats.dropped_huge;
        continue;
      }
    }
    // Merging: the predicted box containing the centroid (or touched by the
    // cluster's extent); the nearest centre
    // when boxes overlap, so two close tracks keep their own clusters.
    double best = 1e300;
    for (std::size_t h = 0; h < nh; ++h) {
      const Box2& b = hints[h].box;
      if (!inside_box(b, config_.merge_margin, cx_[c], cy_[c]) && !boxes_overlap(b, extent, 0.0)) continue;
      const double d2 = (b.x - cx_[c]) * (b.x - cx_[c]) + (b.y - cy_[c]) * (b.y - cy_[c]);
      if (d2 < best) {
        best = d2;
        owner_[c] = static_cast<std::int32_t>(h);
      }
    }
    if (owner_[c] >= 0) {
      const auto h = static_cast<std::size_t>(owner_[c]);
      next_[c] = head_[h];
      head_[h] = static_cast<std::int32_t>(c);
    }
  }
  // One detection per predicted box with clusters (A_a) ...
  for (std::size_t h = 0; h < nh && out.size() < max_detections_; ++h) {
    if (head_[h] < 0) continue;
    members_.clear();
    for (std::int32_t c = head_[h]; c >= 0; c = next_[static_cast<std::size_t>(c)]) members_.push_back(static_cast<std::uint32_t>(c));
    std::reverse(members_.begin(), members_.end());  // cluster order, for determinism of the sums
    Detection det;
    det.track = static_cast<std::int32_t>(h);
    fit(pts, &hints[h], det);
    out.push_back(det);
    ++stats.merged;
  }
  // ... and one per remaining cluster.
  for (std::size_t c = 0; c < nc && out.size() < max_detections_; ++c) {
    if (owner_[c] != -1) continue;
    members_.clear();
    members_.push_back(static_cast<std::uint32_t>(c));
    Detection det;
    fit(pts, nullptr, det);
    out.push_back(det);
  }
  stats.detections = static_cast<std::uint32_t>(out.size());
}

void Detector::fit(const PointCloud& pts, const TrackHint* hint, Detection& det) noexcept {
  const auto& clusters = clusterer_.clusters();
  const auto& idx = clusterer_.indices();
  // Gather the points relative to their centroid (float precision near the box).
  double sx = 0, sy = 0, st = 0;
  float zmax = 0.0F;
  std::uint32_t n = 0;
  for (const std::uint32_t c : members_) {
    for (std::uint32_t k = clusters[c].begin; k < clusters[c].end; ++k) {
      const std::uint32_t p = idx[k];
      sx += pts.x[p];
      sy += pts.y[p];
      st += pts.t_offset_ns.size() > p ? pts.t_offset_ns[p] : 0U;
      zmax = std::max(zmax, pts.z[p]);
      ++n;
    }
  }
  if (n == 0) return;
  const double cx = sx / n, cy = sy / n;
  gx_.clear();
  gy_.clear();
  for (const std::uint32_t c : members_) {
    for (std::uint32_t k = clusters[c].begin; k < clusters[c].end; ++k) {
      const std::uint32_t p = idx[k];
      gx_.push_back(static_cast<float>(pts.x[p] - cx));
      gy_.push_back(static_cast<float>(pts.y[p] - cy));
    }
  }
  det.num_points = n;
  det.num_clusters = static_cast<std::uint32_t>(members_.size());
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
