#include "sim/collisions.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/object_list.hpp"
#include "sim/trajectory.hpp"

namespace rt::sim {

namespace {

using Corners = std::array<std::array<double, 2>, 4>;

Corners footprint(const ActorSpec& a, const ActorPose& p) noexcept {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  Corners k{};
  const std::array<std::array<double, 2>, 4> sign{{{1, 1}, {1, -1}, {-1, -1}, {-1, 1}}};
  for (std::size_t i = 0; i < 4; ++i) {
    const double u = 0.5 * a.l * sign[i][0], v = 0.5 * a.w * sign[i][1];
    k[i] = {p.x + c * u - s * v, p.y + s * u + c * v};
  }
  return k;
}

// Penetration depth of two convex quadrilaterals by the separating axis test:
// the smallest overlap of their projections over the eight edge normals
// (<= 0 when they are apart).
double penetration(const Corners& a, const Corners& b) noexcept {
  double depth = 1e300;
  for (const Corners* poly : {&a, &b}) {
    for (std::size_t i = 0; i < 4; ++i) {
      const auto& p = (*poly)[i];
      const auto& q = (*poly)[(i + 1) % 4];
      double nx = q[1] - p[1], ny = p[0] - q[0];
      const double len = std::hypot(nx, ny);
      if (len < 1e-12) continue;
      nx /= len;
      ny /= len;
      double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
      for (std::size_t k = 0; k < 4; ++k) {
        const double pa = nx * a[k][0] + ny * a[k][1], pb = nx * b[k][0] + ny * b[k][1];
        a0 = std::min(a0, pa);
        a1 = std::max(a1, pa);
        b0 = std::min(b0, pb);
        b1 = std::max(b1, pb);
      }
      depth = std::min(depth, std::min(a1, b1) - std::max(a0, b0));
    }
  }
  return depth;
}

}  // namespace

std::vector<Collision> find_collisions(const Scenario& sc, double step_s, double tolerance_m) {
  std::vector<Trajectory> traj;
  traj.reserve(sc.actors.size());
  for (const ActorSpec& a : sc.actors) traj.emplace_back(a);
  std::vector<Collision> out;
  std::vector<int> slot(sc.actors.size() * sc.actors.size(), -1);  // pair -> index into out
  std::vector<ActorPose> pose(sc.actors.size());
  const auto steps = static_cast<long>(std::ceil(sc.duration_s / step_s));
  for (long k = 0; k <= steps; ++k) {
    const double t = std::min(sc.duration_s, static_cast<double>(k) * step_s);
    for (std::size_t i = 0; i < traj.size(); ++i) pose[i] = traj[i].at(t);
    for (std::size_t i = 0; i < traj.size(); ++i) {
      if (!pose[i].active) continue;
      const double ri = 0.5 * std::hypot(sc.actors[i].l, sc.actors[i].w);
      for (std::size_t j = i + 1; j < traj.size(); ++j) {
        if (!pose[j].active) continue;
        const double rj = 0.5 * std::hypot(sc.actors[j].l, sc.actors[j].w);
        if (std::hypot(pose[i].x - pose[j].x, pose[i].y - pose[j].y) > ri + rj) continue;
        const double d = penetration(footprint(sc.actors[i], pose[i]), footprint(sc.actors[j], pose[j]));
        if (d <= tolerance_m) continue;
        int& s = slot[i * sc.actors.size() + j];
        if (s < 0) {
          s = static_cast<int>(out.size());
          out.push_back({sc.actors[i].id, sc.actors[j].id, t, t, d});
        }
        Collision& c = out[static_cast<std::size_t>(s)];
        c.t_last = t;
        c.depth = std::max(c.depth, d);
      }
    }
  }
  return out;
}

std::string describe(const Scenario& sc, const Collision& c) {
  auto cls = [&](int id) -> const char* {
    for (const ActorSpec& a : sc.actors) {
      if (a.id == id) return class_name(a.cls);
    }
    return "?";
  };
  char buf[200];
  std::snprintf(buf, sizeof buf, "actors %d (%s) and %d (%s) overlap by %.2f m from t = %.2f s to %.2f s", c.a, cls(c.a), c.b,
                cls(c.b), c.depth, c.t_first, c.t_last);
  return buf;
}

}  // namespace rt::sim
