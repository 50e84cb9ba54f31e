// Plane polygons given as lists of [x, y] vertices, in either orientation.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace rt {

// Even-odd rule; a point on an edge may fall either way.
inline bool point_in_polygon(const std::vector<std::array<double, 2>>& poly, double x, double y) noexcept {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = poly[i][0], yi = poly[i][1], xj = poly[j][0], yj = poly[j][1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

// Signed area (counter-clockwise positive).
inline double polygon_area(const std::vector<std::array<double, 2>>& poly) noexcept {
  double a = 0.0;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) a += poly[j][0] * poly[i][1] - poly[i][0] * poly[j][1];
  return 0.5 * a;
}

// True when the closed segments p-q and r-s share a point.
inline bool segments_intersect(const std::array<double, 2>& p, const std::array<double, 2>& q, const std::array<double, 2>& r,
                               const std::array<double, 2>& s) noexcept {
  auto orient = [](const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
    const double v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    return (v > 0.0) - (v < 0.0);
  };
  auto on = [](const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
    return std::min(a[0], b[0]) <= c[0] && c[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= c[1] &&
           c[1] <= std::max(a[1], b[1]);
  };
  const int o1 = orient(p, q, r), o2 = orient(p, q, s), o3 = orient(r, s, p), o4 = orient(r, s, q);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on(p, q, r)) || (o2 == 0 && on(p, q, s)) || (o3 == 0 && on(r, s, p)) || (o4 == 0 && on(r, s, q));
}

// Empty when poly is a simple polygon (at least 3 vertices, an area, no two
// edges crossing), else what is wrong with it.
inline std::string polygon_problem(const std::vector<std::array<double, 2>>& poly) {
  if (poly.size() < 3) return "a polygon needs at least 3 vertices, got " + std::to_string(poly.size());
  if (std::abs(polygon_area(poly)) < 1e-6) return "the polygon has no area (its vertices are on one line)";
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (segments_intersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]))
        return "edges " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " cross (not a simple polygon)";
    }
  }
  return {};
}

// The corners of a rectangle centred at (x, y), length l along yaw, width w
// across it, counter-clockwise.
inline std::vector<std::array<double, 2>> rectangle(double x, double y, double l, double w, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw), hl = 0.5 * l, hw = 0.5 * w;
  return {{x + hl * c - hw * s, y + hl * s + hw * c},
          {x - hl * c - hw * s, y - hl * s + hw * c},
          {x - hl * c + hw * s, y - hl * s - hw * c},
          {x + hl * c + hw * s, y + hl * s - hw * c}};
}

// The intersection of two convex polygons given counter-clockwise
// (Sutherland-Hodgman: `subject` clipped by each edge of `clip`).
inline std::vector<std::array<double, 2>> convex_intersection(std::vector<std::array<double, 2>> subject,
                                                              const std::vector<std::array<double, 2>>& clip) {
  std::vector<std::array<double, 2>> in;
  for (std::size_t i = 0, j = clip.size() - 1; i < clip.size() && !subject.empty(); j = i++) {
    const auto& a = clip[j];
    const auto& b = clip[i];
    // > 0: left of the edge a -> b (inside, for a counter-clockwise clip)
    auto side = [&](const std::array<double, 2>& p) { return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]); };
    in.swap(subject);
    subject.clear();
    for (std::size_t k = 0, m = in.size() - 1; k < in.size(); m = k++) {
      const auto& p = in[m];
      const auto& q = in[k];
      const double sp = side(p), sq = side(q);
      if ((sp >= 0.0) != (sq >= 0.0)) {
        const double t = sp / (sp - sq);
        subject.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
      }
      if (sq >= 0.0) subject.push_back(q);
    }
  }
  return subject;
}

// Intersection over union of two rectangles in the plane (bird's-eye-view
// IoU of two boxes); 0 when either has no area.
inline double rectangle_iou(const std::vector<std::array<double, 2>>& a, const std::vector<std::array<double, 2>>& b) {
  const double aa = std::abs(polygon_area(a)), ab = std::abs(polygon_area(b));
  if (aa <= 0.0 || ab <= 0.0) return 0.0;
  const auto inter = convex_intersection(a, b);
  const double ai = inter.size() >= 3 ? std::abs(polygon_area(inter)) : 0.0;
  return ai / (aa + ab - ai);
}

}  // namespace rt
