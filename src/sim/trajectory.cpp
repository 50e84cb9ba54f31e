#include "sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rt::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;

double wrap(double a) noexcept {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

struct Pt {
  double x, y;
};
}  // namespace

Trajectory::Trajectory(const ActorSpec& spec) {
  t_start_ = spec.start_s;
  const auto& wp = spec.waypoints;
  if (wp.size() <= 1) {
    // A parked actor: present for the whole scenario.
    parked_ = true;
    parked_yaw_ = spec.yaw_deg * kPi / 180.0;
    px_ = {wp.empty() ? 0.0 : wp[0].x};
    py_ = {wp.empty() ? 0.0 : wp[0].y};
    heading_ = {parked_yaw_};
    t_start_ = 0.0;
    t_end_ = std::numeric_limits<double>::infinity();
    return;
  }
  // 1. Dense polyline with each interior corner replaced by a quadratic Bezier
  //    from r before to r after the waypoint (r <= half of each leg).
  std::vector<Pt> dense;
  std::vector<std::size_t> wp_dense(wp.size(), 0);  // dense index nearest to each waypoint
  auto lerp = [](Pt a, Pt b, double u) { return Pt{a.x + (b.x - a.x) * u, a.y + (b.y - a.y) * u}; };
  auto leg_len = [&](std::size_t i) { return std::hypot(wp[i + 1].x - wp[i].x, wp[i + 1].y - wp[i].y); };
  Pt cur{wp[0].x, wp[0].y};
  dense.push_back(cur);
  for (std::size_t i = 1; i < wp.size(); ++i) {
    const Pt p{wp[i].x, wp[i].y};
    const Pt prev{wp[i - 1].x, wp[i - 1].y};
    const double lin = leg_len(i - 1);
    if (i + 1 < wp.size() && wp[i].stop_s <= 0.0 && lin > 1e-6 && leg_len(i) > 1e-6) {
      const double r = std::min({spec.turn_radius, 0.5 * lin, 0.5 * leg_len(i)});
      const Pt next{wp[i + 1].x, wp[i + 1].y};
      const Pt a = lerp(p, prev, r / lin), b = lerp(p, next, r / leg_len(i));
      // Straight part up to a.
      const double l1 = std::hypot(a.x - cur.x, a.y - cur.y);
      const int n1 = std::max(1, static_cast<int>(l1 / 0.02));
      for (int k = 1; k <= n1; ++k) dense.push_back(lerp(cur, a, static_cast<double>(k) / n1));
      const int n2 = 200;
      std::size_t best = dense.size();
      double best_d = 1e18;
      for (int k = 1; k <= n2; ++k) {
        const double u = static_cast<double>(k) / n2;
        const Pt q{(1 - u) * (1 - u) * a.x + 2 * u * (1 - u) * p.x + u * u * b.x,
                   (1 - u) * (1 - u) * a.y + 2 * u * (1 - u) * p.y + u * u * b.y};
        dense.push_back(q);
        const double dd = std::hypot(q.x - p.x, q.y - p.y);
        if (dd < best_d) {
          best_d = dd;
          best = dense.size() - 1;
        }
      }
      wp_dense[i] = best;
      cur = b;
    } else {
      const double l1 = std::hypot(p.x - cur.x, p.y - cur.y);
      const int n1 = std::max(1, static_cast<int>(l1 / 0.02));
      for (int k = 1; k <= n1; ++k) dense.push_back(lerp(cur, p, static_cast<double>(k) / n1));
      wp_dense[i] = dense.size() - 1;
      cur = p;
    }
  }
  // 2. Arc length of the dense polyline, resampled at ds_.
  std::vector<double> sd(dense.size(), 0.0);
  for (std::size_t i = 1; i < dense.size(); ++i)
    sd[i] = sd[i - 1] + std::hypot(dense[i].x - dense[i - 1].x, dense[i].y - dense[i - 1].y);
  const double total = sd.back();
  const auto n = static_cast<std::size_t>(std::ceil(total / ds_)) + 1;
  px_.resize(n);
  py_.resize(n);
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = std::min(total, static_cast<double>(i) * ds_);
    while (j + 2 < dense.size() && sd[j + 1] < s) ++j;
    const double seg = std::max(1e-12, sd[j + 1] - sd[j]);
    const double u = std::clamp((s - sd[j]) / seg, 0.0, 1.0);
    px_[i] = dense[j].x + (dense[j + 1].x - dense[j].x) * u;
    py_[i] = dense[j].y + (dense[j + 1].y - dense[j].y) * u;
  }
  heading_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(n - 1, i + 1);
    heading_[i] = std::atan2(py_[b] - py_[a], px_[b] - px_[a]);
  }
  // 3. Static speed limit along the path: leg speeds and curvature, then a
  //    backward pass so braking for a turn starts early enough.
  std::vector<double> vlim(n, spec.speed);
  std::vector<double> stop_s_at, stop_dwell;
  {
    double v = spec.speed;
    std::size_t leg = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double s = static_cast<double>(i) * ds_;
      while (leg + 1 < wp.size() && s >= sd[wp_dense[leg + 1]] - 1e-9) {
        ++leg;
        if (wp[leg].speed >= 0.0) v = wp[leg].speed;
      }
      if (leg == 0 && wp[0].speed >= 0.0) v = wp[0].speed;
      vlim[i] = v;
      if (i > 0 && i + 1 < n) {
        const double k = std::abs(wrap(heading_[i + 1] - heading_[i - 1])) / (2 * ds_);  // curvature [1/m]
        if (k > 1e-4) vlim[i] = std::min(vlim[i], std::sqrt(spec.lateral_accel / k));
      }
    }
    for (std::size_t i = n - 1; i-- > 0;)
      vlim[i] = std::min(vlim[i], std::sqrt(vlim[i + 1] * vlim[i + 1] + 2 * spec.decel * ds_));
    for (std::size_t i = 1; i < wp.size(); ++i) {
      if (wp[i].stop_s > 0.0) {
        stop_s_at.push_back(sd[wp_dense[i]]);
        stop_dwell.push_back(wp[i].stop_s);
      }
    }
  }
  // 4. Integrate in time: accelerate towards the limit, brake for the next stop
  //    (v <= sqrt(2 a_brake d)), dwell, and end at the last waypoint.
  double s = 0.0, v = std::min(spec.speed, vlim[0]), dwell = 0.0;
  std::size_t next_stop = 0;
  s_of_t_.push_back(0.0);
  const double s_end = total;
  for (int step = 0; step < 20'000'000 && s < s_end - 1e-6; ++step) {
    if (dwell > 0.0) {
      dwell -= dt_;
      s_of_t_.push_back(s);
      continue;
    }
    const auto i = std::min(n - 1, static_cast<std::size_t>(s / ds_));
    double target = vlim[i];
    if (next_stop < stop_s_at.size()) {
      const double d = stop_s_at[next_stop] - s;
      target = std::min(target, std::sqrt(2.0 * spec.decel * std::max(0.0, d)));
      if (d <= std::max(v, 0.05) * dt_ + 1e-9) {  // reaches the stop within this step
        s = stop_s_at[next_stop];
        v = 0.0;
        dwell = stop_dwell[next_stop];
        ++next_stop;
        s_of_t_.push_back(s);
        continue;
      }
    }
    v = v < target ? std::min(target, v + spec.accel * dt_) : target;
    v = std::max(v, 0.05);  // never creep forever towards a stop point
    s = std::min(s_end, s + v * dt_);
    s_of_t_.push_back(s);
  }
  t_end_ = t_start_ + static_cast<double>(s_of_t_.size() - 1) * dt_;
}

ActorPose Trajectory::at(double t) const noexcept {
  ActorPose p;
  if (parked_) {
    p.active = true;
    p.x = px_[0];
    p.y = py_[0];
    p.yaw = parked_yaw_;
    return p;
  }
  if (t < t_start_ || t > t_end_) return p;
  p.active = true;
  const double u = (t - t_start_) / dt_;
  const auto k = std::min(s_of_t_.size() - 2, static_cast<std::size_t>(u));
  const double f = std::clamp(u - static_cast<double>(k), 0.0, 1.0);
  const double s = s_of_t_[k] + (s_of_t_[k + 1] - s_of_t_[k]) * f;
  const double v = (s_of_t_[k + 1] - s_of_t_[k]) / dt_;
  const double q = s / ds_;
  const auto i = std::min(px_.size() - 2, static_cast<std::size_t>(q));
  const double g = std::clamp(q - static_cast<double>(i), 0.0, 1.0);
  p.x = px_[i] + (px_[i + 1] - px_[i]) * g;
  p.y = py_[i] + (py_[i + 1] - py_[i]) * g;
  p.yaw = heading_[i] + wrap(heading_[i + 1] - heading_[i]) * g;
  p.yaw = wrap(p.yaw);
  p.vx = v * std::cos(p.yaw);
  p.vy = v * std::sin(p.yaw);
  p.yaw_rate = v * wrap(heading_[i + 1] - heading_[i]) / ds_;
  return p;
}

}  // namespace rt::sim
