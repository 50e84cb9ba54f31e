// The preprocessing stage as it was before the blocked, vectorised filter
// (commit bbd4047): a point-by-point reference whose outputs the stage must
// reproduce bit for bit (tests/preprocess/test_preprocess_reference.cpp).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "core/mounting.hpp"
#include "core/point_cloud.hpp"
#include "preprocess/preprocess_config.hpp"
#include "preprocess/preprocessor.hpp"
#include "preprocess/voxel_grid.hpp"

namespace rt::reference {

inline void fit_ground(const RigidTransform& tf_, const PreprocessConfig& config_, std::array<double, 3>& ground_,
                       const PointCloud& in, std::size_t n) noexcept {
  // Least squares z = a x + b y + c over the points within ground_fit_band of
  // the current estimate, twice: from z = 0, then from the first fit. Sums
  // only (no scratch); a fit with too few points, a singular system or a
  // slope beyond ground_fit_max_slope keeps the flat ground.
  ground_ = {0.0, 0.0, 0.0};
  const double band = config_.ground_fit_band;
  if (!(band > 0.0)) return;
  const auto& r = tf_.r;
  const double rmin2 = config_.min_range * config_.min_range, rmax2 = config_.max_range * config_.max_range;
  for (int pass = 0; pass < 2; ++pass) {
    double sxx = 0, sxy = 0, syy = 0, sx = 0, sy = 0, sn = 0, sxz = 0, syz = 0, sz = 0;
    for (std::size_t i = 0; i < n; i += 2) {  // every other point is plenty for three parameters
      const double px = in.x[i], py = in.y[i], pz = in.z[i];
      const double d2 = px * px + py * py + pz * pz;
      if (!(d2 >= rmin2 && d2 <= rmax2)) continue;
      const double bx = r[0] * px + r[1] * py + r[2] * pz + tf_.t[0];
      const double by = r[3] * px + r[4] * py + r[5] * pz + tf_.t[1];
      const double bz = r[6] * px + r[7] * py + r[8] * pz + tf_.t[2];
      if (std::abs(bz - (ground_[0] * bx + ground_[1] * by + ground_[2])) > band) continue;
      sxx += bx * bx;
      sxy += bx * by;
      syy += by * by;
      sx += bx;
      sy += by;
      sn += 1.0;
      sxz += bx * bz;
      syz += by * bz;
      sz += bz;
    }
    if (sn < 100.0) return;
    // Normal equations [sxx sxy sx; sxy syy sy; sx sy sn] [a b c]' = [sxz syz sz]' by Cramer's rule.
    const double det = sxx * (syy * sn - sy * sy) - sxy * (sxy * sn - sy * sx) + sx * (sxy * sy - syy * sx);
    if (!(std::abs(det) > 1e-9 * sn * sn * sn)) return;
    const double a = (sxz * (syy * sn - sy * sy) - sxy * (syz * sn - sy * sz) + sx * (syz * sy - syy * sz)) / det;
    const double b = (sxx * (syz * sn - sz * sy) - sxz * (sxy * sn - sy * sx) + sx * (sxy * sz - syz * sx)) / det;
    const double c = (sxx * (syy * sz - sy * syz) - sxy * (sxy * sz - syz * sx) + sxz * (sxy * sy - syy * sx)) / det;
    if (!(std::abs(a) <= config_.ground_fit_max_slope && std::abs(b) <= config_.ground_fit_max_slope) || !std::isfinite(c)) {
      ground_ = {0.0, 0.0, 0.0};
      return;
    }
    ground_ = {a, b, c};
  }
}


inline void process(const MountingConfig& mounting, const PreprocessConfig& config_, std::size_t max_points_, VoxelGrid& voxel_,
                    std::array<double, 3>& ground_, const PointCloud& in, PointCloud& out, PreprocessStats& stats) noexcept {
  const RigidTransform tf_ = sensor_to_base(mounting);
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
  fit_ground(tf_, config_, ground_, in, n);
  const float ga = static_cast<float>(ground_[0]), gb = static_cast<float>(ground_[1]), gc = static_cast<float>(ground_[2]);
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
    const float bx = r0 * sx + r1 * sy + r2 * sz + tx;
    const float by = r3 * sx + r4 * sy + r5 * sz + ty;
    const float hz = bz - (ga * bx + gb * by + gc);  // height above the ground plane
    if (hz <= ground || bz > ceiling) continue;
    ++after_ground;
    // Step 3: static objects (crop boxes in the base frame).
    bool inside = false;
    for (const CropBox& b : config_.static_boxes) {
      if (bx >= b.min[0] && bx <= b.max[0] && by >= b.min[1] && by <= b.max[1] && bz >= b.min[2] && bz <= b.max[2]) {
        inside = true;
        break;
      }
    }
    if (inside) continue;
    ++after_static;
    // Step 4: voxel grid (centroid per voxel, leaf 0.1 m by default).
    voxel_.add(bx, by, hz, has_i ? in.intensity[i] : 0.0F, has_r ? in.ring[i] : std::uint16_t{0}, has_t ? in.t_offset_ns[i] : 0U);
  }
  voxel_.finish(out);
  stats.after_range = after_range;
  stats.after_ground = after_ground;
  stats.after_static = after_static;
  stats.dropped_capacity += static_cast<std::uint32_t>(voxel_.dropped());
  stats.after_voxel = static_cast<std::uint32_t>(out.size());
}

}  // namespace rt::reference
