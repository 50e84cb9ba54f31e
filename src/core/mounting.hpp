// The sensor's mounting pose and the sensor -> base transform T_s->b.
//
// Convention (used by the preprocessor and the simulator alike):
//   p_b = t + Rz(yaw) * Ry(pitch) * Rx(roll) * p_s,   t = (0, 0, height)
// with right-handed axes (x forward, y left, z up) and a positive pitch that
// turns the sensor's +x axis towards the ground. The paper's node: height
// 5.9 m, pitch 20 deg down, roll 180 deg (mounted upside down), yaw 0.
#pragma once

#include <array>
#include <cmath>

#include "core/config_fields.hpp"

namespace rt {

struct MountingConfig {
  double height = 5.9;      // [m] paper: 5.9 m
  double roll_deg = 180.0;  // [deg] paper: 180 (mounted upside down)
  double pitch_deg = 20.0;  // [deg] positive = looking down; paper: 20
  double yaw_deg = 0.0;     // [deg] paper: 0
  // Levelling (roadside-calibrate, src/calibrate): with auto_level the daemon
  // fits height, roll and pitch from the ground over the first auto_seconds
  // before it starts (the configured roll picks upright / upside down; yaw
  // stays as configured), and every drift_check_s compares one frame's ground
  // with the mounting in use.
  bool auto_level = false;
  double auto_seconds = 10.0;   // [s] of frames fitted at start
  double drift_check_s = 10.0;  // [s] between drift checks; 0 = off
  double drift_tilt_deg = 0.5;  // [deg] tilt of the ground beyond which the mounting has drifted
  double drift_height_m = 0.1;  // [m] height change beyond which the mounting has drifted

  template <class V> void visit(V& v) {
    v.field("height", height, {.unit = "m", .min = 0.0, .max = 100.0, .doc = "sensor height above the ground"});
    v.field("roll_deg", roll_deg, {.unit = "deg", .min = -180.0, .max = 180.0, .doc = "roll of the sensor about its x axis"});
    v.field("pitch_deg", pitch_deg, {.unit = "deg", .min = -90.0, .max = 90.0, .doc = "pitch of the sensor; positive looks down"});
    v.field("yaw_deg", yaw_deg, {.unit = "deg", .min = -180.0, .max = 180.0, .doc = "yaw of the sensor in the base frame"});
    v.field("auto", auto_level,
            {.doc = "fit height, roll and pitch from the ground over the first auto_seconds before starting (as "
                    "roadside-calibrate does); the configured roll picks upright or upside down, yaw is kept; when no ground is "
                    "found the configured values are used"});
    v.field("auto_seconds", auto_seconds,
            {.unit = "s", .min = 0.5, .max = 600.0, .doc = "frames fitted at start by mounting.auto"});
    v.field(
        "drift_check_s", drift_check_s,
        {.unit = "s",
         .min = 0.0,
         .max = 86400.0,
         .doc =
             "interval of the drift check: one frame's ground against the mounting in use (a knock, a sagging pole); 0 = off"});
    v.field("drift_tilt_deg", drift_tilt_deg,
            {.unit = "deg",
             .min = 0.01,
             .max = 90.0,
             .doc = "ground tilt (median of the last 5 checks) beyond which the mounting is reported drifted"});
    v.field("drift_height_m", drift_height_m,
            {.unit = "m",
             .min = 0.001,
             .max = 10.0,
             .doc = "height change (median of the last 5 checks) beyond which the mounting is reported drifted"});
  }
};

// Rigid transform p_b = R * p_s + t, R row-major.
struct RigidTransform {
  std::array<double, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> t{0, 0, 0};

  std::array<double, 3> apply(double x, double y, double z) const noexcept {
    return {r[0] * x + r[1] * y + r[2] * z + t[0], r[3] * x + r[4] * y + r[5] * z + t[1], r[6] * x + r[7] * y + r[8] * z + t[2]};
  }
  // The inverse transform (base -> sensor).
  RigidTransform inverse() const noexcept {
    RigidTransform inv;
    inv.r = {r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]};
    for (int i = 0; i < 3; ++i) {
      inv.t[i] = -(inv.r[i * 3 + 0] * t[0] + inv.r[i * 3 + 1] * t[1] + inv.r[i * 3 + 2] * t[2]);
    }
    return inv;
  }
};

inline RigidTransform sensor_to_base(const MountingConfig& m) noexcept {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double cr = std::cos(m.roll_deg * kDeg), sr = std::sin(m.roll_deg * kDeg);
  const double cp = std::cos(m.pitch_deg * kDeg), sp = std::sin(m.pitch_deg * kDeg);
  const double cy = std::cos(m.yaw_deg * kDeg), sy = std::sin(m.yaw_deg * kDeg);
  // Rz(yaw) * Ry(pitch) * Rx(roll)
  RigidTransform tf;
  tf.r = {cy * cp,
          cy * sp * sr - sy * cr,
          cy * sp * cr + sy * sr,
          sy * cp,
          sy * sp * sr + cy * cr,
          sy * sp * cr - cy * sr,
          -sp,
          cp * sr,
          cp * cr};
  tf.t = {0.0, 0.0, m.height};
  return tf;
}

}  // namespace rt
