// Preprocessing stage: sensor frame -> object points in the base frame.
// Paper, section "Point Cloud Preprocessing": T_s->b, range/FOV limits, ground
// removal, static crop boxes, voxel grid.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/mounting.hpp"
#include "core/point_cloud.hpp"
#include "preprocess/background_model.hpp"
#include "preprocess/preprocess_config.hpp"
#include "preprocess/voxel_grid.hpp"

namespace rt {

// Points left after each step, for the diagnostics.
struct PreprocessStats {
  std::uint32_t input = 0;
  std::uint32_t after_range = 0;       // range and field-of-view limits
  std::uint32_t after_ground = 0;      // also after the max_z ceiling
  std::uint32_t after_static = 0;      // after the crop boxes
  std::uint32_t after_background = 0;  // after the learned background
  std::uint32_t after_voxel = 0;
  std::uint32_t dropped_capacity = 0;  // points ignored because a frame exceeded the reserved capacity
};

class Preprocessor {
 public:
  // Default scratch capacity when no hint is given [points per frame].
  static constexpr std::size_t kDefaultMaxPoints = 131072;

  // `max_points` sizes the internal scratch (the largest frame expected,
  // e.g. FrameSource::max_points_per_frame()); larger frames are processed up
  // to that many points and the rest is counted in stats.dropped_capacity.
  Preprocessor(const MountingConfig& mounting, const PreprocessConfig& config, std::size_t max_points = kDefaultMaxPoints);
  // Applies a new configuration (between frames, from the same thread as process()).
  void reconfigure(const MountingConfig& mounting, const PreprocessConfig& config);
  // Re-sizes the scratch for frames of up to `max_points` points (allocates; not per frame).
  void reserve(std::size_t max_points);
  // `in` is in the sensor frame; `out` receives object points in the base frame.
  // `out` must have capacity reserved by the caller; it is never grown here.
  // `stamp_ns`: the frame's sensor time, for the background model's clocks (0: 10 Hz assumed).
  // `background` (optional): receives the returns above the ground that the
  // learned background removed (base frame x, y, height above the ground),
  // up to its reserved capacity (never grown here): the tracker holds parked
  // vehicles with them (tracking.background_hold).
  void process(const PointCloud& in, PointCloud& out, PreprocessStats& stats, std::int64_t stamp_ns = 0,
               PointCloud* background = nullptr) noexcept;

  BackgroundModel& background() noexcept { return background_; }
  const BackgroundModel& background() const noexcept { return background_; }

  const RigidTransform& sensor_to_base_transform() const noexcept { return tf_; }
  // The ground plane z = a x + b y + c of the last frame (base frame; {0, 0, 0} = flat).
  const std::array<double, 3>& ground_plane() const noexcept { return ground_; }
  // The tilt of the last frame against the ground's long-term mean (base
  // frame rotation about x and y [rad] taking this frame to the mean; the
  // pole's shake), with the model on; {0, 0} otherwise.
  const std::array<double, 2>& tilt() const noexcept { return tilt_; }

 private:
  MountingConfig mounting_;
  PreprocessConfig config_;
  RigidTransform tf_;
  VoxelGrid voxel_;
  BackgroundModel background_;
  std::size_t max_points_ = 0;
  PointCloud* background_out_ = nullptr;         // process()'s `background`, during the call
  std::array<double, 3> ground_{0.0, 0.0, 0.0};  // a, b [1], c [m]
  std::array<double, 2> ground_ref_{0.0, 0.0};   // the ground's long-term slopes a, b (the reference attitude)
  bool have_ground_ref_ = false;
  std::array<double, 2> tilt_{0.0, 0.0};

  // A crop box with float bounds whose float comparisons equal the double
  // comparisons of PreprocessConfig's box (the smallest float >= min, the
  // largest float <= max), so the per-point test stays in float lanes.
  struct FloatBox {
    float min[3];
    float max[3];
  };
  std::vector<FloatBox> boxes_;
  // The ground fit's points (every other input point within range), in the
  // base frame, transformed once per frame for both fitting passes.
  std::vector<double> gx_, gy_, gz_;

  void prepare_boxes();
  void fit_ground(const PointCloud& in, std::size_t n) noexcept;
  // The pole's shake from the ground plane, handed to the background model.
  void estimate_tilt() noexcept;
  template <int kFov> void filter_points(const PointCloud& in, std::size_t n, PreprocessStats& stats) noexcept;
};

}  // namespace rt
