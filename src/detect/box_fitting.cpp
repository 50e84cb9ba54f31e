#include "detect/box_fitting.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace rt {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double wrap_angle(double a) noexcept {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

namespace {
// Extents and sums of the projections C1 = p·e1 and C2 = p·e2, e1 = (c, s), e2 = (-s, c).
struct Projection {
  float c1min = std::numeric_limits<float>::max(), c1max = -std::numeric_limits<float>::max();
  float c2min = std::numeric_limits<float>::max(), c2max = -std::numeric_limits<float>::max();
  float s1 = 0.0F, s2 = 0.0F;
};

Projection project(const float* x, const float* y, std::size_t n, float c, float s) noexcept {
  Projection p;
  for (std::size_t i = 0; i < n; ++i) {
    const float a = x[i] * c + y[i] * s;
    const float b = -x[i] * s + y[i] * c;
    p.c1min = std::min(p.c1min, a);
    p.c1max = std::max(p.c1max, a);
    p.c2min = std::min(p.c2min, b);
    p.c2max = std::max(p.c2max, b);
    p.s1 += a;
    p.s2 += b;
  }
  return p;
}
}  // namespace

Box2 box_at_yaw(const float* x, const float* y, std::size_t n, double cx, double cy, double yaw) noexcept {
  const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
  Box2 box;
  if (n == 0) return box;
  const Projection p = project(x, y, n, c, s);
  const double m1 = 0.5 * (p.c1min + p.c1max), m2 = 0.5 * (p.c2min + p.c2max);
  box.x = cx + m1 * c - m2 * s;
  box.y = cy + m1 * s + m2 * c;
  box.yaw = yaw;
  box.l = p.c1max - p.c1min;
  box.w = p.c2max - p.c2min;
  return box;
}

Box2 fit_lshape(const float* fx, const float* fy, std::size_t n_fit, const float* ax, const float* ay, std::size_t n_all,
                double cx, double cy, const LShapeParams& p) noexcept {
  if (n_fit < 2) return box_at_yaw(ax, ay, n_all, cx, cy, p.theta_min);
  const float d0 = static_cast<float>(p.d0);
  const float nf = static_cast<float>(n_fit);
  // β(θ) of the closeness criterion (Zhang et al. 2017, Algorithm 4).
  auto closeness = [&](double theta) noexcept {
    const float c = static_cast<float>(std::cos(theta)), s = static_cast<float>(std::sin(theta));
    // Pass 1: extents and sums of the projections C1 (on e1) and C2 (on e2).
    const Projection pr = project(fx, fy, n_fit, c, s);
    const float c1min = pr.c1min, c1max = pr.c1max, c2min = pr.c2min, c2max = pr.c2max, s1 = pr.s1, s2 = pr.s2;
    // Per axis, the edge whose distance vector has the smaller norm;
    // ||cmax - C||^2 = n cmax^2 - 2 cmax ΣC + ΣC^2 (closed form, no pass).
    const bool use_max1 = nf * c1max * c1max - 2 * c1max * s1 < nf * c1min * c1min - 2 * c1min * s1;
    const bool use_max2 = nf * c2max * c2max - 2 * c2max * s2 < nf * c2min * c2min - 2 * c2min * s2;
    // Pass 2: β = Σ 1 / max(min(d1, d2), d0).
    float score = 0.0F;
    for (std::size_t i = 0; i < n_fit; ++i) {
      const float a = fx[i] * c + fy[i] * s;
      const float b = -fx[i] * s + fy[i] * c;
      const float d1 = use_max1 ? c1max - a : a - c1min;
      const float d2 = use_max2 ? c2max - b : b - c2min;
      score += 1.0F / std::max(std::min(d1, d2), d0);
    }
    return score;
  };
  // Algorithm 1's search over θ, coarse to fine: a coarse pass at
  // p.coarse_factor steps, then the fine step around the best coarse angle.
  const double step = std::max(p.step, 1e-4);
  const double coarse = step * std::max(1, p.coarse_factor);
  double best_theta = p.theta_min;
  float best_score = -1.0F;
  auto search = [&](double lo, double hi, double st) noexcept {
    const int steps = static_cast<int>(std::floor((hi - lo) / st + 1e-9)) + 1;
    for (int k = 0; k < steps; ++k) {
      const double theta = lo + k * st;
      const float score = closeness(theta);
      if (score > best_score) {
        best_score = score;
        best_theta = theta;
      }
    }
  };
  search(p.theta_min, p.theta_max, coarse);
  if (coarse > step) {
    const double centre = best_theta;
    search(std::max(p.theta_min, centre - coarse + step), std::min(p.theta_max, centre + coarse - step), step);
  }
  return box_at_yaw(ax, ay, n_all, cx, cy, best_theta);
}

Box2 fit_cylinder(const float* x, const float* y, std::size_t n, double cx, double cy, double yaw) noexcept {
  Box2 aabb = box_at_yaw(x, y, n, cx, cy, 0.0);
  const double d = std::max(aabb.l, aabb.w);
  aabb.l = d;
  aabb.w = d;
  aabb.yaw = yaw;
  return aabb;
}

bool boxes_overlap(const Box2& a, const Box2& b, double margin) noexcept {
  // Two convex shapes are disjoint iff their projections on some edge normal are.
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double ca = std::cos(a.yaw), sa = std::sin(a.yaw), cb = std::cos(b.yaw), sb = std::sin(b.yaw);
  const double ha[2] = {0.5 * a.l + margin, 0.5 * a.w + margin}, hb[2] = {0.5 * b.l + margin, 0.5 * b.w + margin};
  const double axes[4][2] = {{ca, sa}, {-sa, ca}, {cb, sb}, {-sb, cb}};
  return std::none_of(std::begin(axes), std::end(axes), [&](const auto& n) {
    const double ra = ha[0] * std::abs(n[0] * ca + n[1] * sa) + ha[1] * std::abs(-n[0] * sa + n[1] * ca);
    const double rb = hb[0] * std::abs(n[0] * cb + n[1] * sb) + hb[1] * std::abs(-n[0] * sb + n[1] * cb);
    return std::abs(dx * n[0] + dy * n[1]) > ra + rb;
  });
}

}  // namespace rt
