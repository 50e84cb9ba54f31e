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
  voxel_.reserve(max_points);
}

void Preprocessor::process(const PointCloud& in, PointCloud& out, PreprocessStats& stats) noexcept {
  out.clear();
  stats = {};
  stats.input = static_cast<std::uint32_t>(in.size());
  std::size_t n = in.size();
  if (n > max_points_) {
    stats.dropped_capacity = static_cast<std::uint32_t>(n - max_points_);
    n = max_points_;
  }
  // One pass: every step decides on the point, the survivors go straight into
  // the voxel grid (no intermediate cloud).
  // Step 1: range and horizontal FOV, in the sensor frame (where they are
  // defined): the azimuth of the ray about the sensor's own z axis.
  const float rmin2 = static_cast<float>(config_.min_range * config_.min_range);
  const float rmax2 = static_cast<float>(config_.max_range * config_.max_range);
  const bool full_fov = config_.fov_deg >= 360.0;
  const double half_fov = config_.fov_deg * 0.5 * 3.14159265358979323846 / 180.0;
  const float cos_half = static_cast<float>(std::cos(half_fov));
  const float cos2_half = cos_half * cos_half;
  const bool wide = half_fov > 0.5 * 3.14159265358979323846;  // FOV above 180 deg
  const float ground = static_cast<float>(config_.ground_z);
  const float ceiling = static_cast<float>(config_.max_z);
  const auto& r = tf_.r;
  const float r0 = static_cast<float>(r[0]), r1 = static_cast<float>(r[1]), r2 = static_cast<float>(r[2]);
  const float r3 = static_cast<float>(r[3]), r4 = static_cast<float>(r[4]), r5 = static_cast<float>(r[5]);
  const float r6 = static_cast<float>(r[6]), r7 = static_cast<float>(r[7]), r8 = static_cast<float>(r[8]);
  const float tx = static_cast<float>(tf_.t[0]), ty = static_cast<float>(tf_.t[1]), tz = static_cast<float>(tf_.t[2]);
  const bool has_i = in.intensity.size() >= n, has_r = in.ring.size() >= n, has_t = in.t_offset_ns.size() >= n;
  std::uint32_t after_range = 0, after_ground = 0, after_static = 0;
  voxel_.begin(config_.voxel_leaf, n);
  for (std::size_t i = 0; i < n; ++i) {
    const float sx = in.x[i], sy = in.y[i], sz = in.z[i];
    const float d2 = sx * sx + sy * sy + sz * sz;
    if (!(d2 >= rmin2 && d2 <= rmax2)) continue;  // also drops NaN
    if (!full_fov) {
      // |azimuth| <= half FOV  <=>  x >= |(x, y)| cos(half), without the square root.
      const float h2 = sx * sx + sy * sy;
      const bool inside = wide ? (sx >= 0.0F || sx * sx <= cos2_half * h2) : (sx >= 0.0F && sx * sx >= cos2_half * h2);
      if (!inside) continue;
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
    ++after_static;
    // Step 4: voxel grid (centroid per voxel, leaf 0.1 m by default).
    voxel_.add(bx, by, bz, has_i ? in.intensity[i] : 0.0F, has_r ? in.ring[i] : std::uint16_t{0},
               has_t ? in.t_offset_ns[i] : 0U);
  }
  voxel_.finish(out);
  stats.after_range = after_range;
  stats.after_ground = after_ground;
  stats.after_static = after_static;
  stats.dropped_capacity += static_cast<std::uint32_t>(voxel_.dropped());
  stats.after_voxel = static_cast<std::uint32_t>(out.size());
}

}  // namespace rt
