// The static visibility map (paper, section "Object management"): polygons of
// statically visible and occluded areas that set the deletion time t_delete(p)
// and block births in occluded areas.
#pragma once

#include <array>
#include <vector>

#include "track/tracking_config.hpp"

namespace rt {

enum class MapZone { kVisible, kOccluded, kOutside };

// Even-odd point-in-polygon test (vertices in either orientation).
bool point_in_polygon(const std::vector<std::array<double, 2>>& poly, double x, double y) noexcept;

// Occluded wins over visible where both contain p. Without any polygon the
// whole plane is visible (a site without a map behaves as the paper's default).
MapZone map_zone(const std::vector<MapArea>& areas, double x, double y) noexcept;

// The first lane that contains p, or nullptr.
const Lane* lane_at(const std::vector<Lane>& lanes, double x, double y) noexcept;

// Distance from p to a polygon's boundary, 0 inside it.
double distance_to_polygon(const std::vector<std::array<double, 2>>& poly, double x, double y) noexcept;

// The nearest lane within `reach` of p whose direction of travel runs along
// `axis` [rad] (modulo 180°, within `tolerance` [rad]), or nullptr.
const Lane* lane_along(const std::vector<Lane>& lanes, double x, double y, double axis, double reach, double tolerance) noexcept;

// t_delete(p) [s] for a zone.
double delete_time(const TrackingConfig& cfg, MapZone zone) noexcept;

}  // namespace rt
