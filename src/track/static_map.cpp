#include "track/static_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/portable_math.hpp"

namespace rt {

bool point_in_polygon(const std::vector<std::array<double, 2>>& poly, double x, double y) noexcept {
  bool inside = false;
  const std::size_t n = poly.size();
  if (n < 3) return false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = poly[i][0], yi = poly[i][1], xj = poly[j][0], yj = poly[j][1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

MapZone map_zone(const std::vector<MapArea>& areas, double x, double y) noexcept {
  if (areas.empty()) return MapZone::kVisible;
  bool visible = false;
  for (const MapArea& a : areas) {
    if (!point_in_polygon(a.vertices, x, y)) continue;
    if (a.kind == MapArea::Kind::kOccluded) return MapZone::kOccluded;
    visible = true;
  }
  return visible ? MapZone::kVisible : MapZone::kOutside;
}

const Lane* lane_at(const std::vector<Lane>& lanes, double x, double y) noexcept {
  for (const Lane& l : lanes)
    if (point_in_polygon(l.vertices, x, y)) return &l;
  return nullptr;
}

double distance_to_polygon(const std::vector<std::array<double, 2>>& poly, double x, double y) noexcept {
  if (point_in_polygon(poly, x, y)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double ax = poly[j][0], ay = poly[j][1], ex = poly[i][0] - ax, ey = poly[i][1] - ay;
    const double len2 = ex * ex + ey * ey;
    const double u = len2 > 0.0 ? std::clamp(((x - ax) * ex + (y - ay) * ey) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, rt::norm2d(x - ax - u * ex, y - ay - u * ey));
  }
  return best;
}

const Lane* lane_along(const std::vector<Lane>& lanes, double x, double y, double axis, double reach, double tolerance) noexcept {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const Lane* best = nullptr;
  double best_d = reach;
  for (const Lane& l : lanes) {
    if (std::abs(std::cos(axis - l.heading_deg * kDeg)) < std::cos(tolerance)) continue;  // across the axis
    const double d = distance_to_polygon(l.vertices, x, y);
    if (d <= best_d) {
      best_d = d;
      best = &l;
    }
  }
  return best;
}

double delete_time(const TrackingConfig& cfg, MapZone zone) noexcept {
  switch (zone) {
    case MapZone::kVisible: return cfg.t_delete_visible;
    case MapZone::kOccluded: return cfg.t_delete_occluded;
    case MapZone::kOutside: return cfg.t_delete_outside;
  }
  return cfg.t_delete_visible;
}

}  // namespace rt
