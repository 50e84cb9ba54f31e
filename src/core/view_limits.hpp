// What the sensor can see, in the base frame: range, horizontal and vertical
// field of view, in the sensor's own frame (where they are defined).
//
// The tracker asks it whether the space just beyond a box's end is in view:
// where it is not, the end is where the view stops, not where the object
// stops (a truck entering at the 30 m range limit, or leaving under the pole),
// and the box is held by its other end.
#pragma once

#include <cmath>

#include "core/mounting.hpp"

namespace rt {

struct ViewLimits {
  bool known = false;              // false: everything counts as visible
  RigidTransform base_to_sensor;
  double height = 0.0;             // [m] of the sensor above the base origin
  double min_range = 0.0, max_range = 0.0;  // [m] 3D range in the sensor frame
  double half_fov = 0.0;           // [rad] horizontal half field of view about the sensor's x axis
  double min_elevation = 0.0, max_elevation = 0.0;  // [rad] vertical field of view
  double beam_spacing = 0.0;       // [rad] vertical angle between adjacent beams; 0 = unknown

  // Ground distance between two adjacent beams' hits on a horizontal surface
  // at height z, seen at ground range rho (0 when unknown or not below the sensor).
  double beam_gap(double rho, double z) const noexcept {
    const double dh = height - z;
    if (!known || beam_spacing <= 0.0 || dh <= 0.2) return 0.0;
    return (rho * rho + dh * dh) / dh * beam_spacing;
  }

  bool visible(double x, double y, double z) const noexcept {
    if (!known) return true;
    const auto p = base_to_sensor.apply(x, y, z);
    const double h = std::hypot(p[0], p[1]);
    const double r = std::hypot(h, p[2]);
    if (r < min_range || r > max_range) return false;
    if (half_fov < 3.14159265358979323846 && std::abs(std::atan2(p[1], p[0])) > half_fov) return false;
    const double el = std::atan2(p[2], h);
    return el >= min_elevation && el <= max_elevation;
  }
};

inline ViewLimits make_view_limits(const MountingConfig& m, double min_range, double max_range, double fov_deg,
                                   double min_elevation_deg, double max_elevation_deg,
                                   double beam_spacing_deg) noexcept {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  ViewLimits v;
  v.known = true;
  v.base_to_sensor = sensor_to_base(m).inverse();
  v.height = m.height;
  v.min_range = min_range;
  v.max_range = max_range;
  v.half_fov = 0.5 * fov_deg * kDeg;
  v.min_elevation = min_elevation_deg * kDeg;
  v.max_elevation = max_elevation_deg * kDeg;
  v.beam_spacing = beam_spacing_deg * kDeg;
  return v;
}

}  // namespace rt
