// Box models for one cluster (paper, section "Object Detection"):
// L-shape fitting after Zhang et al. 2017, "Efficient L-Shape Fitting for
// Vehicle Detection Using Laser Scanners", Algorithm 1 (search over θ) with
// the closeness criterion (Algorithm 4), and cylinder fitting.
#pragma once

#include <cstddef>

namespace rt {

// An oriented rectangle in the ground plane (base frame).
struct Box2 {
  double x = 0.0, y = 0.0;  // centre [m]
  double yaw = 0.0;         // direction of the `l` edge [rad]
  double l = 0.0, w = 0.0;  // extents along yaw and across it [m]
};

struct LShapeParams {
  double theta_min = 0.0;   // [rad] search window start
  double theta_max = 0.0;   // [rad] search window end (inclusive when reached by the step)
  double step = 0.0174533;  // [rad]
  double d0 = 0.01;         // [m] closeness floor
  int coarse_factor = 4;    // the first pass steps coarse_factor * step; 1 = exhaustive
};

// Searches θ over [theta_min, theta_max] maximising the closeness criterion
// of the points (`fx`, `fy`, n_fit of them, coordinates relative to (cx, cy)).
// The rectangle's extents are then taken from all `n_all` points (`ax`, `ay`,
// also relative), so a subsampled search still gives the full box.
// The box's `l` edge is along the returned yaw, whatever its size.
Box2 fit_lshape(const float* fx, const float* fy, std::size_t n_fit, const float* ax, const float* ay, std::size_t n_all,
                double cx, double cy, const LShapeParams& p) noexcept;

// The rectangle of the points at a fixed yaw (relative coordinates, as above).
Box2 box_at_yaw(const float* x, const float* y, std::size_t n, double cx, double cy, double yaw) noexcept;

// Cylinder model: centre of the axis-aligned extent, diameter its larger side,
// l = w = diameter, at the given yaw (the paper uses 0 for new objects).
Box2 fit_cylinder(const float* x, const float* y, std::size_t n, double cx, double cy, double yaw) noexcept;

// True when the two oriented rectangles, each grown by `margin` [m] on every
// side, intersect (separating axis test over the four edge normals).
bool boxes_overlap(const Box2& a, const Box2& b, double margin) noexcept;

// Normalises an angle to (-pi, pi].
double wrap_angle(double a) noexcept;

}  // namespace rt
