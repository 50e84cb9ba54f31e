#include "preprocess/preprocessor.hpp"

#include <cmath>

namespace rt {

Preprocessor::Preprocessor(const MountingConfig& mounting, const PreprocessConfig& config,
                           std::size_t max_points)
    : mounting_(mounting), config_(config), tf_(sensor_to_base(mounting)) {
  reserve(max_points);
}

void Preprocessor::reconfigure(const MountingConfig& mounting, const PreprocessConfig& config) {
  mounting_ = mounting;
  config_ = config;
  tf_ = sensor_to_base(mounting);
}

void Preprocessor::reserve(std::size_t max_points) {
  max_points_ = max_points;
  base_.reserve(max_points);
  keep_.reserve(max_points);
  voxel_.reserve(max_points);
}

void Preprocessor::process(const PointCloud& in, PointCloud& out, PreprocessStats& stats) noexcept {
  out.clear();
  base_.clear();
  keep_.clear();
  stats = {};
  stats.input = static_cast<std::uint32_t>(in.size());
  std::size_t n = in.size();
  if (n > max_points_) {
    stats.dropped_capacity = static_cast<std::uint32_t>(n - max_points_);
    n = max_points_;
  }
  // Step 1: range and horizontal FOV, in the sensor frame (where they are defined).
  // The FOV is the azimuth of the sensor-frame ray about the sensor's own z axis.
  const float rmin2 = static_cast<float>(config_.min_range * config_.min_range);
  const float rmax2 = static_cast<float>(config_.max_range * config_.max_range);
  const bool full_fov = config_.fov_deg >= 360.0;
  const float half_fov = static_cast<float>(config_.fov_deg * 0.5 * 3.14159265358979323846 / 180.0);
  const float cos_half = std::cos(half_fov);
  const float ground = static_cast<float>(config_.ground_z);
  const float ceiling = static_cast<float>(config_.max_z);
  const auto& r = tf_.r;
  const float r0 = static_cast<float>(r[0]), r1 = static_cast<float>(r[1]), r2 = static_cast<float>(r[2]);
  const float r3 = static_cast<float>(r[3]), r4 = static_cast<float>(r[4]), r5 = static_cast<float>(r[5]);
  const float r6 = static_cast<float>(r[6]), r7 = static_cast<float>(r[7]), r8 = static_cast<float>(r[8]);
  const float tx = static_cast<float>(tf_.t[0]), ty = static_cast<float>(tf_.t[1]), tz = static_cast<float>(tf_.t[2]);
  std::uint32_t after_range = 0, after_ground = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float sx = in.x[i], sy = in.y[i], sz = in.z[i];
    if (!std::isfinite(sx) || !std::isfinite(sy) || !std::isfinite(sz)) continue;
    const float d2 = sx * sx + sy * sy + sz * sz;
    if (d2 < rmin2 || d2 > rmax2) continue;
    if (!full_fov) {
      // |azimuth| <= half FOV  <=>  x >= |(x, y)| cos(half), with the half-plane for > 90 deg.
      const float h = std::sqrt(sx * sx + sy * sy);
      if (sx < h * cos_half) continue;
    }
    ++after_range;
    // Step 2: T_s->b (core/mounting.hpp), then ground removal (z <= p_z,min) and the ceiling.
    const float bz = r6 * sx + r7 * sy + r8 * sz + tz;
    if (bz <= ground || bz > ceiling) continue;
    ++after_ground;
    const float bx = r0 * sx + r1 * sy + r2 * sz + tx;
    const float by = r3 * sx + r4 * sy + r5 * sz + ty;
    // Step 3: static objects (crop boxes in the base frame).
    bool inside = false;
    for (const CropBox& b : config_.static_boxes) {
      if (bx >= b.min[0] && bx <= b.max[0] && by >= b.min[1] && by <= b.max[1] && bz >= b.min[2] &&
          bz <= b.max[2]) {
        inside = true;
        break;
      }
    }
    if (inside) continue;
    keep_.push_back(static_cast<std::uint32_t>(base_.size()));
    base_.push_back(bx, by, bz, in.intensity.size() > i ? in.intensity[i] : 0.0F,
                    in.ring.size() > i ? in.ring[i] : std::uint16_t{0},
                    in.t_offset_ns.size() > i ? in.t_offset_ns[i] : 0U);
  }
  stats.after_range = after_range;
  stats.after_ground = after_ground;
  stats.after_static = static_cast<std::uint32_t>(keep_.size());
  // Step 4: voxel grid (centroid per voxel, leaf 0.1 m by default).
  voxel_.filter(base_, keep_, config_.voxel_leaf, out);
  stats.dropped_capacity += static_cast<std::uint32_t>(voxel_.dropped());
  stats.after_voxel = static_cast<std::uint32_t>(out.size());
}

}  // namespace rt
