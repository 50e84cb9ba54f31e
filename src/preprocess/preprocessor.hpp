// Preprocessing stage: sensor frame -> object points in the base frame.
// Paper, section "Point Cloud Preprocessing": T_s->b, range/FOV limits, ground
// removal, static crop boxes, voxel grid.
#pragma once

#include <cstdint>

#include "core/point_cloud.hpp"
#include "preprocess/preprocess_config.hpp"

namespace rt {

// Points left after each step, for the diagnostics.
struct PreprocessStats {
  std::uint32_t input = 0;
  std::uint32_t after_range = 0;   // range and field-of-view limits
  std::uint32_t after_ground = 0;
  std::uint32_t after_static = 0;
  std::uint32_t after_voxel = 0;
};

class Preprocessor {
 public:
  Preprocessor(const MountingConfig& mounting, const PreprocessConfig& config);
  // Applies a new configuration (between frames, from the same thread as process()).
  void reconfigure(const MountingConfig& mounting, const PreprocessConfig& config);
  // `in` is in the sensor frame; `out` receives object points in the base frame.
  void process(const PointCloud& in, PointCloud& out, PreprocessStats& stats) noexcept;

 private:
  MountingConfig mounting_;
  PreprocessConfig config_;
};

}  // namespace rt
