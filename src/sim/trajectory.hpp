// An actor's motion: a path through its waypoints with rounded corners, and a
// speed profile with comfortable acceleration, braking before stops and turns
// (v <= sqrt(a_lat / curvature)), and dwell times at stops. Precomputed once
// into tables, so a pose at any time is an O(1) lookup.
#pragma once

#include <vector>

#include "sim/scenario.hpp"

namespace rt::sim {

struct ActorPose {
  bool active = false;    // false before start_s and after the path's end
  double x = 0, y = 0;    // [m] box centre on the ground plane (z from the ground)
  double yaw = 0;         // [rad] heading, CCW from +x
  double vx = 0, vy = 0;  // [m/s]
  double yaw_rate = 0;    // [rad/s]
};

class Trajectory {
 public:
  explicit Trajectory(const ActorSpec& spec);
  // Pose at scenario time t [s].
  ActorPose at(double t) const noexcept;
  double end_time() const noexcept { return t_end_; }

 private:
  // The path, resampled at a uniform arc-length step.
  double ds_ = 0.05;  // [m]
  std::vector<double> px_, py_, heading_;
  // Arc length at uniform time steps.
  double dt_ = 0.02;  // [s]
  std::vector<double> s_of_t_;
  double t_start_ = 0, t_end_ = 0;
  bool parked_ = false;
  double parked_yaw_ = 0;
};

}  // namespace rt::sim
