// Where one moving object lies relative to another, along and across their
// common motion: the one test behind "two tracks are one body" (a cyclist
// tracked twice, a truck cut in two), used by the detector (do not share a
// group out between them) and the tracker (delete the smaller).
#pragma once

#include <cmath>

#include "core/portable_math.hpp"

namespace rt {

struct PlanarMotion {
  double x = 0.0, y = 0.0;    // [m] centre
  double vx = 0.0, vy = 0.0;  // [m/s]
};

struct RelativeMotion {
  double speed = 0.0;    // [m/s] of the mean velocity
  double dv = 0.0;       // [m/s] |v_a - v_b|
  double along = 0.0;    // [m] |centre distance| along the mean velocity
  double lateral = 0.0;  // [m] |centre distance| across it
};

// Along and lateral are 0 when the mean velocity is 0 (no motion, no axis).
inline RelativeMotion relative_motion(const PlanarMotion& a, const PlanarMotion& b) noexcept {
  RelativeMotion r;
  const double vx = 0.5 * (a.vx + b.vx), vy = 0.5 * (a.vy + b.vy);
  r.speed = rt::norm2d(vx, vy);
  r.dv = rt::norm2d(a.vx - b.vx, a.vy - b.vy);
  if (r.speed <= 0.0) return r;
  const double ux = vx / r.speed, uy = vy / r.speed;
  const double dx = a.x - b.x, dy = a.y - b.y;
  r.along = std::abs(dx * ux + dy * uy);
  r.lateral = std::abs(-dx * uy + dy * ux);
  return r;
}

}  // namespace rt
