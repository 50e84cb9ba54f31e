#include "detect/person_split.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/portable_math.hpp"

namespace rt {

void PersonSplitter::configure(const PersonSplitParams& params) {
  p_ = params;
  const std::size_t n = p_.max_points;
  order_.reserve(n);
  parent_.reserve(n);
  label_.reserve(n);
  root_part_.reserve(n);
  parts_.reserve(n);
}

std::uint32_t PersonSplitter::find(std::uint32_t a) noexcept {
  while (parent_[a] != a) {
    parent_[a] = parent_[parent_[a]];
    a = parent_[a];
  }
  return a;
}

std::size_t PersonSplitter::split(const PointCloud& pts, const std::vector<std::uint32_t>& ids, const ViewLimits& view) noexcept {
  const std::size_t n = ids.size();
  if (p_.tolerance <= 0.0 || n < 2 * static_cast<std::size_t>(p_.min_points) || n > p_.max_points) return 0;
  // A candidate: as tall as a person, wider than one.
  float x0 = std::numeric_limits<float>::max(), x1 = -x0, y0 = x0, y1 = -x0, z1 = -x0;
  for (const std::uint32_t i : ids) {
    x0 = std::min(x0, pts.x[i]);
    x1 = std::max(x1, pts.x[i]);
    y0 = std::min(y0, pts.y[i]);
    y1 = std::max(y1, pts.y[i]);
    z1 = std::max(z1, pts.z[i]);
  }
  if (z1 < p_.min_height || z1 > p_.max_height) return 0;
  if (std::max(x1 - x0, y1 - y0) <= p_.max_width) return 0;
  // Ground-plane single linkage at the finer tolerance: sort by x, sweep.
  order_.resize(n);
  parent_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    order_[k] = static_cast<std::uint32_t>(k);
    parent_[k] = static_cast<std::uint32_t>(k);
  }
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) { return pts.x[ids[a]] < pts.x[ids[b]]; });
  const auto tol = static_cast<float>(p_.tolerance);
  const float tol2 = tol * tol;
  for (std::size_t a = 0; a < n; ++a) {
    const std::uint32_t ia = ids[order_[a]];
    for (std::size_t b = a + 1; b < n; ++b) {
      const std::uint32_t ib = ids[order_[b]];
      const float dx = pts.x[ib] - pts.x[ia];
      if (dx > tol) break;
      const float dy = pts.y[ib] - pts.y[ia];
      if (dx * dx + dy * dy > tol2) continue;
      const std::uint32_t ra = find(order_[a]), rb = find(order_[b]);
      if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  // Parts and their extents.
  parts_.clear();
  root_part_.assign(n, std::numeric_limits<std::uint32_t>::max());
  label_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t r = find(static_cast<std::uint32_t>(k));
    if (root_part_[r] == std::numeric_limits<std::uint32_t>::max()) {
      root_part_[r] = static_cast<std::uint32_t>(parts_.size());
      const float big = std::numeric_limits<float>::max();
      parts_.push_back({big, -big, big, -big, big, -big, 0.0, 0.0, 1e300, -1e300, 1e300, -1e300, 0});
    }
    const std::uint32_t q = root_part_[r];
    label_[k] = q;
    Part& pt = parts_[q];
    const std::uint32_t i = ids[k];
    pt.x0 = std::min(pt.x0, pts.x[i]);
    pt.x1 = std::max(pt.x1, pts.x[i]);
    pt.y0 = std::min(pt.y0, pts.y[i]);
    pt.y1 = std::max(pt.y1, pts.y[i]);
    pt.z0 = std::min(pt.z0, pts.z[i]);
    pt.z1 = std::max(pt.z1, pts.z[i]);
    pt.sx += pts.x[i];
    pt.sy += pts.y[i];
    ++pt.n;
  }
  // Bearing interval of each part, about the candidate's centroid bearing.
  double gx = 0.0, gy = 0.0;
  for (const Part& pt : parts_) {
    gx += pt.sx;
    gy += pt.sy;
  }
  const double gr = rt::norm2d(gx, gy);
  const double ux = gr > 1e-9 ? gx / gr : 1.0, uy = gr > 1e-9 ? gy / gr : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    Part& pt = parts_[label_[k]];
    const std::uint32_t i = ids[k];
    const double along = pts.x[i] * ux + pts.y[i] * uy;
    const double b = std::atan2(-pts.x[i] * uy + pts.y[i] * ux, along);
    pt.c0 = std::min(pt.c0, b);
    pt.c1 = std::max(pt.c1, b);
    pt.a0 = std::min(pt.a0, along);
    pt.a1 = std::max(pt.a1, along);
  }
  // Every part with twice min_points or more (and a quarter of the largest part's)
  // must be one person; strays go to the nearest person. Parts are
  // renumbered 0..people-1 (root_part_ reused).
  std::uint32_t largest = 0;
  for (const Part& pt : parts_) largest = std::max(largest, pt.n);
  const std::uint32_t stray = std::max(2 * p_.min_points, largest / 4);
  std::uint32_t people = 0;
  for (std::size_t q = 0; q < parts_.size(); ++q) {
    const Part& pt = parts_[q];
    if (pt.n < stray) {
      root_part_[q] = std::numeric_limits<std::uint32_t>::max();
      continue;
    }
    // Across the line of sight at least min_across, and not deeper along it
    // than twice that width: a person's visible surface faces the sensor.
    const double across = (pt.c1 - pt.c0) * rt::norm2d(pt.sx, pt.sy) / pt.n;
    const bool person = std::max(pt.x1 - pt.x0, pt.y1 - pt.y0) <= p_.max_width && pt.z1 >= p_.min_height &&
                        pt.z1 <= p_.max_height && pt.z0 <= p_.max_bottom && across >= p_.min_across &&
                        pt.a1 - pt.a0 <= 2.0 * across;
    if (!person) return 0;
    root_part_[q] = people++;
  }
  if (people < 2) return 0;
  // People stand side by side as the sensor sees them: a part in the bearing
  // shadow of another (more than half of the narrower one's bearings shared)
  // is the far side of one body, not a second person.
  for (std::size_t a = 0; a < parts_.size(); ++a) {
    if (root_part_[a] == std::numeric_limits<std::uint32_t>::max()) continue;
    for (std::size_t b = 0; b < a; ++b) {
      if (root_part_[b] == std::numeric_limits<std::uint32_t>::max()) continue;
      const double shared = std::min(parts_[a].c1, parts_[b].c1) - std::max(parts_[a].c0, parts_[b].c0);
      const double narrower = std::min(parts_[a].c1 - parts_[a].c0, parts_[b].c1 - parts_[b].c0);
      if (shared > 0.5 * narrower) return 0;
      const Part& pa = parts_[a];
      const Part& pb = parts_[b];
      if (view.shadowed(0.5 * (pa.sx / pa.n + pb.sx / pb.n), 0.5 * (pa.sy / pa.n + pb.sy / pb.n))) return 0;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t q = label_[k];
    if (root_part_[q] == std::numeric_limits<std::uint32_t>::max()) {
      const std::uint32_t i = ids[k];
      double best = std::numeric_limits<double>::max();
      for (std::size_t o = 0; o < parts_.size(); ++o) {
        if (root_part_[o] == std::numeric_limits<std::uint32_t>::max()) continue;
        const double dx = parts_[o].sx / parts_[o].n - pts.x[i], dy = parts_[o].sy / parts_[o].n - pts.y[i];
        if (dx * dx + dy * dy < best) {
          best = dx * dx + dy * dy;
          q = static_cast<std::uint32_t>(o);
        }
      }
    }
    label_[k] = root_part_[q];
  }
  return people;
}

}  // namespace rt
