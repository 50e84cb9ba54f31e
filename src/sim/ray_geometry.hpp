// Ray intersections with the simulator's primitives. Each returns the distance
// t along a unit ray (o + t d) of the first hit with t in (t_min, t_max), or
// a negative value for no hit. Pure, noexcept, no allocation.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace rt::sim {

using Vec3 = std::array<double, 3>;

// Plane z = sx x + sy y + c  (the ground).
inline double ray_plane(const Vec3& o, const Vec3& d, double sx, double sy, double c, double t_max) noexcept {
  // f(t) = o_z + t d_z - sx (o_x + t d_x) - sy (o_y + t d_y) - c = 0
  const double den = d[2] - sx * d[0] - sy * d[1];
  if (std::abs(den) < 1e-12) return -1.0;
  const double t = -(o[2] - sx * o[0] - sy * o[1] - c) / den;
  return (t > 1e-6 && t < t_max) ? t : -1.0;
}

// Box of half-sizes (hl, hw, hh) centred at c, rotated by yaw about z
// (slab test in the box frame, Kay & Kajiya 1986).
inline double ray_box(const Vec3& o, const Vec3& d, const Vec3& c, double yaw, double hl, double hw, double hh,
                      double t_max) noexcept {
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const double px = o[0] - c[0], py = o[1] - c[1], pz = o[2] - c[2];
  // Into the box frame: R(-yaw).
  const double lo[3] = {cy * px + sy * py, -sy * px + cy * py, pz};
  const double ld[3] = {cy * d[0] + sy * d[1], -sy * d[0] + cy * d[1], d[2]};
  const double half[3] = {hl, hw, hh};
  double t0 = 1e-6, t1 = t_max;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(ld[i]) < 1e-12) {
      if (lo[i] < -half[i] || lo[i] > half[i]) return -1.0;
      continue;
    }
    const double inv = 1.0 / ld[i];
    double ta = (-half[i] - lo[i]) * inv, tb = (half[i] - lo[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return -1.0;
  }
  return t0 > 1e-6 ? t0 : -1.0;  // ray origin inside the box: no hit (the sensor is never inside)
}

// Vertical cylinder (axis along z through (cx, cy)), radius r, z in [z0, z1].
inline double ray_cylinder(const Vec3& o, const Vec3& d, double cx, double cy, double r, double z0, double z1,
                           double t_max) noexcept {
  const double px = o[0] - cx, py = o[1] - cy;
  const double a = d[0] * d[0] + d[1] * d[1];
  if (a > 1e-12) {  // the side wall (a vertical ray only sees the cap)
    const double b = px * d[0] + py * d[1];
    const double cc = px * px + py * py - r * r;
    const double disc = b * b - a * cc;
    if (disc < 0.0) return -1.0;
    const double sq = std::sqrt(disc);
    for (const double t : {(-b - sq) / a, (-b + sq) / a}) {
      if (t <= 1e-6 || t >= t_max) continue;
      const double z = o[2] + t * d[2];
      if (z >= z0 && z <= z1) return t;
    }
  }
  // The top cap (seen from the sensor above).
  if (std::abs(d[2]) > 1e-12) {
    const double t = (z1 - o[2]) / d[2];
    if (t > 1e-6 && t < t_max) {
      const double x = px + t * d[0], y = py + t * d[1];
      if (x * x + y * y <= r * r) return t;
    }
  }
  return -1.0;
}

// Sphere of radius r at c.
inline double ray_sphere(const Vec3& o, const Vec3& d, const Vec3& c, double r, double t_max) noexcept {
  const double px = o[0] - c[0], py = o[1] - c[1], pz = o[2] - c[2];
  const double b = px * d[0] + py * d[1] + pz * d[2];
  const double cc = px * px + py * py + pz * pz - r * r;
  const double disc = b * b - cc;
  if (disc < 0.0) return -1.0;
  const double sq = std::sqrt(disc);
  const double t = -b - sq;
  if (t > 1e-6 && t < t_max) return t;
  return -1.0;
}

}  // namespace rt::sim
