// Synthetic scenes for the observer's tests: the faces of boxes that a sensor
// at the base origin sees, sampled on a regular grid with seeded noise.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "core/point_cloud.hpp"

namespace rt::test {

struct SceneBox {
  double x = 0.0, y = 0.0, yaw = 0.0;  // centre [m], heading [rad]
  double l = 4.5, w = 1.8, h = 1.5;    // [m]
};

// Appends the points of the faces of `b` that face the origin (the sensor),
// every `spacing` metres, from z = z0 to z = h, with uniform noise ±noise [m].
// `visible_fraction` < 1 keeps only that share of each face's length (from
// the corner nearest the sensor), as when the box leaves the field of view.
inline void add_box(PointCloud& pc, const SceneBox& b, std::mt19937& rng, double spacing = 0.1, double noise = 0.02,
                    double visible_fraction = 1.0, double z0 = 0.3, std::uint32_t t_ns = 0) {
  std::uniform_real_distribution<double> u(-noise, noise);
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  // Four faces: centre offset along (ex, ey) and half-length of the face.
  struct Face {
    double ox, oy, nx, ny, half;
  };
  const Face faces[4] = {{0.5 * b.l, 0.0, 1.0, 0.0, 0.5 * b.w},
                         {-0.5 * b.l, 0.0, -1.0, 0.0, 0.5 * b.w},
                         {0.0, 0.5 * b.w, 0.0, 1.0, 0.5 * b.l},
                         {0.0, -0.5 * b.w, 0.0, -1.0, 0.5 * b.l}};
  for (const Face& f : faces) {
    const double fcx = b.x + f.ox * c - f.oy * s, fcy = b.y + f.ox * s + f.oy * c;
    const double nx = f.nx * c - f.ny * s, ny = f.nx * s + f.ny * c;
    if (nx * -fcx + ny * -fcy <= 0.0) continue;  // faces away from the sensor
    const double tx = -ny, ty = nx;              // along the face
    // Which end of the face is nearer the sensor: keep the visible share from there.
    const double end_a = std::hypot(fcx + tx * f.half, fcy + ty * f.half);
    const double end_b = std::hypot(fcx - tx * f.half, fcy - ty * f.half);
    const double sign = end_a < end_b ? 1.0 : -1.0;
    const double len = 2.0 * f.half * visible_fraction;
    for (double a = 0.0; a <= len + 1e-9; a += spacing) {
      const double along = sign * (f.half - a);
      for (double z = z0; z <= b.h + 1e-9; z += spacing) {
        pc.push_back(static_cast<float>(fcx + tx * along + u(rng)), static_cast<float>(fcy + ty * along + u(rng)),
                     static_cast<float>(z + u(rng)), 0.0F, 0, t_ns);
      }
    }
  }
}

// A cylinder-like pedestrian: the half of a circle of diameter `d` facing the sensor.
inline void add_person(PointCloud& pc, double x, double y, std::mt19937& rng, double d = 0.5, double h = 1.7) {
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  const double toward = std::atan2(-y, -x);
  for (double a = -1.4; a <= 1.4; a += 0.25) {
    for (double z = 0.3; z <= h; z += 0.1) {
      pc.push_back(static_cast<float>(x + 0.5 * d * std::cos(toward + a) + u(rng)),
                   static_cast<float>(y + 0.5 * d * std::sin(toward + a) + u(rng)), static_cast<float>(z));
    }
  }
}

}  // namespace rt::test
