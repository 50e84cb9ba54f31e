// What the sensor can see, in the base frame: range, horizontal and vertical
// field of view, in the sensor's own frame (where they are defined).
//
// The tracker asks it whether the space just beyond a box's end is in view:
// where it is not, the end is where the view stops, not where the object
// stops (a truck entering at the 30 m range limit, or leaving under the pole),
// and the box is held by its other end.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/portable_math.hpp"
#include "core/mounting.hpp"

namespace rt {

struct ViewLimits {
  bool known = false;  // false: everything counts as visible
  RigidTransform base_to_sensor;
  double height = 0.0;                              // [m] of the sensor above the base origin
  double min_range = 0.0, max_range = 0.0;          // [m] 3D range in the sensor frame
  double half_fov = 0.0;                            // [rad] horizontal half field of view about the sensor's x axis
  double min_elevation = 0.0, max_elevation = 0.0;  // [rad] vertical field of view
  double beam_spacing = 0.0;                        // [rad] vertical angle between adjacent beams; 0 = unknown
  // Footprints of the static objects the preprocessor removes (x0, y0, x1,
  // y1 in the base frame): they still hide what lies behind them.
  std::vector<std::array<double, 4>> occluders;

  // Ground distance between two adjacent beams' hits on a horizontal surface
  // at height z, seen at ground range rho (0 when unknown or not below the sensor).
  double beam_gap(double rho, double z) const noexcept {
    const double dh = height - z;
    if (!known || beam_spacing <= 0.0 || dh <= 0.2) return 0.0;
    return (rho * rho + dh * dh) / dh * beam_spacing;
  }

  // Whether the ground-plane ray from below the sensor to (x, y) passes
  // through a static occluder's footprint before it gets there.
  bool shadowed(double x, double y) const noexcept {
    for (const auto& o : occluders) {
      // Slab test of the segment (0, 0) -> (x, y) against the box.
      double t0 = 0.0, t1 = 1.0;
      bool hit = true;
      for (int a = 0; a < 2 && hit; ++a) {
        const double d = a == 0 ? x : y, lo = o[static_cast<std::size_t>(a)], hi = o[static_cast<std::size_t>(a) + 2];
        if (std::abs(d) < 1e-12) {
          hit = lo <= 0.0 && 0.0 <= hi;
          continue;
        }
        double ta = lo / d, tb = hi / d;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit && t0 < 1.0) return true;
    }
    return false;
  }

  bool visible(double x, double y, double z) const noexcept {
    if (!known) return true;
    const auto p = base_to_sensor.apply(x, y, z);
    const double h = rt::norm2d(p[0], p[1]);
    const double r = rt::norm2d(h, p[2]);
    if (r < min_range || r > max_range) return false;
    if (half_fov < 3.14159265358979323846 && std::abs(std::atan2(p[1], p[0])) > half_fov) return false;
    const double el = std::atan2(p[2], h);
    return el >= min_elevation && el <= max_elevation;
  }
};

inline ViewLimits make_view_limits(const MountingConfig& m, double min_range, double max_range, double fov_deg,
                                   double min_elevation_deg, double max_elevation_deg, double beam_spacing_deg) noexcept {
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
