// The scenario simulator: ray-casts one sensor frame at a time against the
// scene (ground, poles, walls, trees, actors) and returns per-pixel ranges in
// the Ouster layout plus the frame's ground truth.
//
// Time: frame k (counting on across loops) starts its rotation at sensor time
//   rotation_start_ns = start_epoch_ns + k * period_ns,
// column m is measured at rotation_start_ns + m * period_ns / columns_per_frame,
// and the frame's stamp is the time of its first window column. Scenario time
// restarts at 0 on every loop: t = (k mod frames_per_run) * period + offset.
// Ground truth poses are taken at the stamp (the first column's time).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/sensor_model.hpp"
#include "sim/trajectory.hpp"

namespace rt::sim {

struct ActorTruth {
  int id = 0;
  ObjectClass cls = ObjectClass::kOther;
  double x = 0, y = 0, z = 0;  // [m] box centre, base frame
  double l = 0, w = 0, h = 0;  // [m]
  double yaw = 0;              // [rad]
  double vx = 0, vy = 0;       // [m/s]
  int hits = 0;                // lidar returns on the actor in this frame
};

// What a pixel hit (for tests and statistics).
inline constexpr std::int32_t kHitNone = -1;
inline constexpr std::int32_t kHitGround = -2;
inline constexpr std::int32_t kHitStatic = -3;

struct FrameRender {
  std::int64_t frame_index = 0;        // global frame counter
  std::uint16_t frame_id = 0;          // the packets' 16-bit frame id
  std::int64_t rotation_start_ns = 0;  // sensor time of measurement id 0 [ns]
  std::int64_t stamp_ns = 0;           // sensor time of the first window column [ns]
  // Per pixel, index = window column * pixels_per_column + beam.
  std::vector<std::uint32_t> range_mm;  // 0 = no return
  std::vector<std::uint8_t> reflectivity;
  std::vector<std::uint16_t> signal;
  std::vector<std::uint16_t> nir;
  std::vector<std::int32_t> hit;   // actor index into Scenario::actors, or kHit*
  std::vector<double> point_base;  // xyz of each return in the base frame [m] (when kept)
  std::vector<ActorTruth> truth;   // active actors at stamp_ns
};

class Simulator {
 public:
  explicit Simulator(Scenario scenario);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  const Scenario& scenario() const noexcept;
  const SensorModel& sensor() const noexcept;
  std::int64_t frames_per_run() const noexcept;  // frames in one pass of the scenario
  void set_start_epoch_ns(std::int64_t ns) noexcept;
  // Keep the xyz of every return in FrameRender::point_base (tests).
  void set_keep_points(bool keep) noexcept;

  // Renders global frame k into `out` (buffers reused: no allocation once warm).
  void render(std::int64_t k, FrameRender& out) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rt::sim
