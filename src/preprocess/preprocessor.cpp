#include "preprocess/preprocessor.hpp"

#include <cfloat>
#include <cmath>
#include <limits>

namespace rt {

namespace {

// Points per block of the filter: the gates of a block are computed in one
// branch-free loop over the columns (vectorised: a fixed trip count over
// local arrays), then only the survivors are visited.
constexpr std::size_t kBlock = 256;

constexpr int kFovFull = 0;    // 360 degrees: no azimuth gate
constexpr int kFovWide = 1;    // above 180 degrees
constexpr int kFovNarrow = 2;  // up to 180 degrees

// The smallest float f with f >= v: for every float x, x >= v  <=>  x >= f.
float float_at_or_above(double v) noexcept {
  if (std::isnan(v)) return std::numeric_limits<float>::quiet_NaN();
  if (v > static_cast<double>(FLT_MAX)) return std::numeric_limits<float>::infinity();
  if (v < -static_cast<double>(FLT_MAX)) return std::isinf(v) ? -std::numeric_limits<float>::infinity() : -FLT_MAX;
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// The largest float f with f <= v: for every float x, x <= v  <=>  x <= f.
float float_at_or_below(double v) noexcept {
  if (std::isnan(v)) return std::numeric_limits<float>::quiet_NaN();
  if (v > static_cast<double>(FLT_MAX)) return std::isinf(v) ? std::numeric_limits<float>::infinity() : FLT_MAX;
  if (v < -static_cast<double>(FLT_MAX)) return -std::numeric_limits<float>::infinity();
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

Preprocessor::Preprocessor(const MountingConfig& mounting, const PreprocessConfig& config, std::size_t max_points)
    : mounting_(mounting), config_(config), tf_(sensor_to_base(mounting)) {
  prepare_boxes();
  background_.configure(config_.background, mounting_);
  reserve(max_points);
}

void Preprocessor::reconfigure(const MountingConfig& mounting, const PreprocessConfig& config) {
  mounting_ = mounting;
  config_ = config;
  tf_ = sensor_to_base(mounting);
  prepare_boxes();
  background_.configure(config_.background, mounting_);
}

void Preprocessor::prepare_boxes() {
  boxes_.clear();
  for (const CropBox& b : config_.static_boxes) {
    FloatBox f{};
    for (int a = 0; a < 3; ++a) {
      f.min[a] = float_at_or_above(b.min[static_cast<std::size_t>(a)]);
      f.max[a] = float_at_or_below(b.max[static_cast<std::size_t>(a)]);
    }
    boxes_.push_back(f);
  }
}

void Preprocessor::reserve(std::size_t max_points) {
  max_points_ = max_points;
  voxel_.reserve(max_points);
  // Every other point, plus one slot the branch-free compaction may write past the last.
  const std::size_t fit_cap = max_points / 2 + 2;
  gx_.assign(fit_cap, 0.0);
  gy_.assign(fit_cap, 0.0);
  gz_.assign(fit_cap, 0.0);
}

void Preprocessor::process(const PointCloud& in, PointCloud& out, PreprocessStats& stats, std::int64_t stamp_ns,
                           PointCloud* background) noexcept {
  out.clear();
  background_out_ = background;
  if (background != nullptr) background->clear();
  stats = {};
  stats.input = static_cast<std::uint32_t>(in.size());
  std::size_t n = in.size();
  if (n > max_points_) {
    stats.dropped_capacity = static_cast<std::uint32_t>(n - max_points_);
    n = max_points_;
  }
  fit_ground(in, n);
  voxel_.begin(config_.voxel_leaf, n);
  const bool model = background_.enabled();
  if (model) {
    background_.begin_frame(stamp_ns);
    estimate_tilt();
  }
  if (config_.fov_deg >= 360.0) {
    filter_points<kFovFull>(in, n, stats);
  } else if (config_.fov_deg * 0.5 * 3.14159265358979323846 / 180.0 > 0.5 * 3.14159265358979323846) {
    filter_points<kFovWide>(in, n, stats);
  } else {
    filter_points<kFovNarrow>(in, n, stats);
  }
  if (model) background_.end_frame();
  voxel_.finish(out);
  background_out_ = nullptr;
  stats.dropped_capacity += static_cast<std::uint32_t>(voxel_.dropped());
  stats.after_voxel = static_cast<std::uint32_t>(out.size());
}

// One pass over the input: every step decides on the point, the survivors go
// straight into the voxel grid (no intermediate cloud).
template <int kFov> void Preprocessor::filter_points(const PointCloud& in, std::size_t n, PreprocessStats& stats) noexcept {
  // Step 1: range and horizontal FOV, in the sensor frame (where they are
  // defined): the azimuth of the ray about the sensor's own z axis.
  const float rmin2 = static_cast<float>(config_.min_range * config_.min_range);
  const float rmax2 = static_cast<float>(config_.max_range * config_.max_range);
  const double half_fov = config_.fov_deg * 0.5 * 3.14159265358979323846 / 180.0;
  const float cos_half = static_cast<float>(std::cos(half_fov));
  const float cos2_half = cos_half * cos_half;
  const float ground = static_cast<float>(config_.ground_z);
  const float ceiling = static_cast<float>(config_.max_z);
  const auto& r = tf_.r;
  const float r0 = static_cast<float>(r[0]), r1 = static_cast<float>(r[1]), r2 = static_cast<float>(r[2]);
  const float r3 = static_cast<float>(r[3]), r4 = static_cast<float>(r[4]), r5 = static_cast<float>(r[5]);
  const float r6 = static_cast<float>(r[6]), r7 = static_cast<float>(r[7]), r8 = static_cast<float>(r[8]);
  const float tx = static_cast<float>(tf_.t[0]), ty = static_cast<float>(tf_.t[1]), tz = static_cast<float>(tf_.t[2]);
  const float ga = static_cast<float>(ground_[0]), gb = static_cast<float>(ground_[1]), gc = static_cast<float>(ground_[2]);
  const bool has_i = in.intensity.size() >= n, has_r = in.ring.size() >= n, has_t = in.t_offset_ns.size() >= n;

  // Block scratch (on the stack: 7 KB, stays in L1).
  alignas(16) float px[kBlock], py[kBlock], pz[kBlock];  // the tail block's padded input
  alignas(16) float bx[kBlock], by[kBlock], bz[kBlock], hz[kBlock], rr[kBlock];
  alignas(16) std::int32_t keep_ground[kBlock];
  alignas(16) std::int32_t in_view[kBlock];  // within the range and field-of-view limits
  std::uint16_t sel[kBlock];
  std::uint32_t after_range = 0, after_ground = 0, after_static = 0, after_background = 0;
  const bool model = background_.enabled();

  for (std::size_t i0 = 0; i0 < n; i0 += kBlock) {
    const float* xs = in.x.data() + i0;
    const float* ys = in.y.data() + i0;
    const float* zs = in.z.data() + i0;
    const std::size_t len = n - i0 < kBlock ? n - i0 : kBlock;
    if (len < kBlock) {
      // The last, partial block: padded with NaN, which no gate passes.
      const float nan = std::numeric_limits<float>::quiet_NaN();
      for (std::size_t j = 0; j < kBlock; ++j) {
        px[j] = j < len ? xs[j] : nan;
        py[j] = j < len ? ys[j] : nan;
        pz[j] = j < len ? zs[j] : nan;
      }
      xs = px;
      ys = py;
      zs = pz;
    }
    // Steps 1 and 2 for the whole block, branch-free. Every expression keeps
    // the operation order of the scalar definition, so the results are
    // bit-identical to a point-by-point evaluation.
    std::int32_t nr = 0, ng = 0;
    for (std::size_t j = 0; j < kBlock; ++j) {
      const float sx = xs[j], sy = ys[j], sz = zs[j];
      const float d2 = sx * sx + sy * sy + sz * sz;
      std::int32_t ok = static_cast<std::int32_t>(d2 >= rmin2) & static_cast<std::int32_t>(d2 <= rmax2);  // NaN fails
      if constexpr (kFov != kFovFull) {
        // |azimuth| <= half FOV  <=>  x >= |(x, y)| cos(half), without the square root.
        const float h2 = sx * sx + sy * sy;
        if constexpr (kFov == kFovWide) {
          ok &= static_cast<std::int32_t>(sx >= 0.0F) | static_cast<std::int32_t>(sx * sx <= cos2_half * h2);
        } else {
          ok &= static_cast<std::int32_t>(sx >= 0.0F) & static_cast<std::int32_t>(sx * sx >= cos2_half * h2);
        }
      }
      // Step 2: T_s->b (core/mounting.hpp), then ground removal (z <= p_z,min
      // above the fitted plane) and the ceiling.
      const float z = r6 * sx + r7 * sy + r8 * sz + tz;
      const float x = r0 * sx + r1 * sy + r2 * sz + tx;
      const float y = r3 * sx + r4 * sy + r5 * sz + ty;
      const float h = z - (ga * x + gb * y + gc);  // height above the ground plane
      const std::int32_t above = static_cast<std::int32_t>(!(h <= ground)) & static_cast<std::int32_t>(!(z > ceiling));
      bx[j] = x;
      by[j] = y;
      rr[j] = d2;
      hz[j] = h;
      bz[j] = z;
      keep_ground[j] = ok & above;
      in_view[j] = ok;
      nr += ok;
      ng += ok & above;
    }
    // The ground's returns within range teach the background model (a vehicle
    // that stops on the road is then nearer than the road's background), in
    // the frames the block learns in (one in update_every: the other blocks
    // skip their ground returns altogether).
    const bool learn_block = model && background_.learns(i0 / kBlock);
    const bool observe = learn_block && background_.compensates();  // the beams' elevations, for the shake
    if (learn_block) {
      for (std::size_t j = 0; j < len; ++j) {
        if (keep_ground[j] != 0 || in_view[j] == 0) continue;
        const std::size_t i = i0 + j;
        const float range = std::sqrt(rr[j]);
        const std::uint16_t ring = has_r ? in.ring[i] : std::uint16_t{0};
        if (observe) background_.observe(ring, zs[j] / range);
        background_.learn_at(background_.column(xs[j], ys[j]), range, ring);
      }
    }
    // The points above the ground, in input order (branch-free compaction).
    std::size_t m = 0;
    for (std::size_t j = 0; j < kBlock; ++j) {
      sel[m] = static_cast<std::uint16_t>(j);
      m += static_cast<std::size_t>(keep_ground[j]);
    }
    // Step 3: static objects (crop boxes in the base frame), on those only.
    if (!boxes_.empty()) {
      std::size_t kept = 0;
      for (std::size_t k = 0; k < m; ++k) {
        const std::size_t j = sel[k];
        const float x = bx[j], y = by[j], z = bz[j];
        bool inside = false;
        for (const FloatBox& b : boxes_) {
          if (x >= b.min[0] && x <= b.max[0] && y >= b.min[1] && y <= b.max[1] && z >= b.min[2] && z <= b.max[2]) {
            inside = true;
            break;
          }
        }
        sel[kept] = static_cast<std::uint16_t>(j);
        kept += inside ? 0U : 1U;
      }
      m = kept;
    }
    after_range += static_cast<std::uint32_t>(nr);
    after_ground += static_cast<std::uint32_t>(ng);
    after_static += static_cast<std::uint32_t>(m);
    // Step 3b: the learned static background (sensor frame: its cell is the
    // return's beam and azimuth).
    if (model) {
      std::size_t kept = 0;
      for (std::size_t k = 0; k < m; ++k) {
        const std::size_t j = sel[k];
        const std::size_t i = i0 + j;
        const bool bg = background_.classify_at(background_.column(xs[j], ys[j]), std::sqrt(rr[j]),
                                                has_r ? in.ring[i] : std::uint16_t{0}, learn_block);
        sel[kept] = static_cast<std::uint16_t>(j);
        kept += bg ? 0U : 1U;
        if (bg && background_out_ != nullptr && background_out_->size() < background_out_->capacity()) {
          background_out_->push_back(bx[j], by[j], hz[j]);
        }
      }
      m = kept;
    }
    after_background += static_cast<std::uint32_t>(m);
    // Step 4: voxel grid (centroid per voxel, leaf 0.1 m by default).
    constexpr std::size_t kAhead = 8;  // table slots requested this many points ahead
    for (std::size_t k = 0; k < m && k < kAhead; ++k) voxel_.prefetch(bx[sel[k]], by[sel[k]], hz[sel[k]]);
    for (std::size_t k = 0; k < m; ++k) {
      if (k + kAhead < m) {
        const std::size_t ja = sel[k + kAhead];
        voxel_.prefetch(bx[ja], by[ja], hz[ja]);
      }
      const std::size_t j = sel[k];
      const std::size_t i = i0 + j;
      voxel_.add(bx[j], by[j], hz[j], has_i ? in.intensity[i] : 0.0F, has_r ? in.ring[i] : std::uint16_t{0},
                 has_t ? in.t_offset_ns[i] : 0U);
    }
  }
  stats.after_range = after_range;
  stats.after_ground = after_ground;
  stats.after_static = after_static;
  stats.after_background = after_background;
}

template void Preprocessor::filter_points<kFovFull>(const PointCloud&, std::size_t, PreprocessStats&) noexcept;
template void Preprocessor::filter_points<kFovWide>(const PointCloud&, std::size_t, PreprocessStats&) noexcept;
template void Preprocessor::filter_points<kFovNarrow>(const PointCloud&, std::size_t, PreprocessStats&) noexcept;

void Preprocessor::estimate_tilt() noexcept {
  // The frame's ground plane against its long-term mean (time constant
  // kTiltMemory frames): the rotation taking this frame's ground normal to
  // the mean's is the tilt of the pole's shake (yaw is not observable from
  // the ground and the shake's is small). A frame whose fit failed (the flat
  // ground kept) is not tilted and does not move the mean.
  constexpr double kTiltMemory = 100.0;  // [frames] 10 s at 10 Hz
  const double a = ground_[0], b = ground_[1];
  tilt_ = {0.0, 0.0};
  if (a == 0.0 && b == 0.0 && ground_[2] == 0.0) {
    background_.set_tilt(0.0, 0.0);
    return;
  }
  if (!have_ground_ref_) {
    ground_ref_ = {a, b};
    have_ground_ref_ = true;
  }
  ground_ref_[0] += (a - ground_ref_[0]) / kTiltMemory;
  ground_ref_[1] += (b - ground_ref_[1]) / kTiltMemory;
  // Normals (-a, -b, 1): w = n_now x n_ref (small angles: the unit lengths are ~1).
  const double n1[3] = {-a, -b, 1.0}, n2[3] = {-ground_ref_[0], -ground_ref_[1], 1.0};
  const double wb[3] = {n1[1] * n2[2] - n1[2] * n2[1], n1[2] * n2[0] - n1[0] * n2[2], n1[0] * n2[1] - n1[1] * n2[0]};
  tilt_ = {wb[0], wb[1]};
  // In the sensor frame: R^T w (R: sensor to base, row-major).
  const auto& r = tf_.r;
  const double wx = r[0] * wb[0] + r[3] * wb[1] + r[6] * wb[2];
  const double wy = r[1] * wb[0] + r[4] * wb[1] + r[7] * wb[2];
  background_.set_tilt(wx, wy);
}

void Preprocessor::fit_ground(const PointCloud& in, std::size_t n) noexcept {
  // Least squares z = a x + b y + c over the points within ground_fit_band of
  // the current estimate, twice: from z = 0, then from the first fit. Every
  // other point within range is transformed once (double) into gx_/gy_/gz_,
  // the first pass summing while they are gathered, the second over them.
  // Same points, same order, same operations as two point-by-point passes
  // (tests/preprocess/reference_preprocess.hpp), so bit-identical. A fit with too few points, a singular system
  // or a slope beyond ground_fit_max_slope keeps the flat ground.
  ground_ = {0.0, 0.0, 0.0};
  const double band = config_.ground_fit_band;
  if (!(band > 0.0)) return;
  const auto& r = tf_.r;
  const double r0 = r[0], r1 = r[1], r2 = r[2], r3 = r[3], r4 = r[4], r5 = r[5], r6 = r[6], r7 = r[7], r8 = r[8];
  const double t0 = tf_.t[0], t1 = tf_.t[1], t2 = tf_.t[2];
  const double rmin2 = config_.min_range * config_.min_range, rmax2 = config_.max_range * config_.max_range;
  double* gx = gx_.data();
  double* gy = gy_.data();
  double* gz = gz_.data();
  const float* xs = in.x.data();
  const float* ys = in.y.data();
  const float* zs = in.z.data();
  // The sums of the normal equations over the points within `band` of z = a x + b y + c.
  struct Sums {
    double sxx = 0, sxy = 0, syy = 0, sx = 0, sy = 0, sn = 0, sxz = 0, syz = 0, sz = 0;
    void add(double bx, double by, double bz) noexcept {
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
  };
  // Solves them into ground_; false: keep the flat ground (ground_ is then {0, 0, 0}).
  auto solve = [this](const Sums& q) noexcept {
    const double sxx = q.sxx, sxy = q.sxy, syy = q.syy, sx = q.sx, sy = q.sy, sn = q.sn, sxz = q.sxz, syz = q.syz, sz = q.sz;
    if (sn < 100.0) return false;
    // Normal equations [sxx sxy sx; sxy syy sy; sx sy sn] [a b c]' = [sxz syz sz]' by Cramer's rule.
    const double det = sxx * (syy * sn - sy * sy) - sxy * (sxy * sn - sy * sx) + sx * (sxy * sy - syy * sx);
    if (!(std::abs(det) > 1e-9 * sn * sn * sn)) return false;
    const double a = (sxz * (syy * sn - sy * sy) - sxy * (syz * sn - sy * sz) + sx * (syz * sy - syy * sz)) / det;
    const double b = (sxx * (syz * sn - sz * sy) - sxz * (sxy * sn - sy * sx) + sx * (sxy * sz - syz * sx)) / det;
    const double c = (sxx * (syy * sz - sy * syz) - sxy * (sxy * sz - syz * sx) + sxz * (sxy * sy - syy * sx)) / det;
    if (!(std::abs(a) <= config_.ground_fit_max_slope && std::abs(b) <= config_.ground_fit_max_slope) || !std::isfinite(c)) {
      ground_ = {0.0, 0.0, 0.0};
      return false;
    }
    ground_ = {a, b, c};
    return true;
  };
  // Pass 1 (from the flat ground z = 0: the residual is bz itself, the points
  // in range being finite), summed while the points are gathered.
  Sums q1;
  std::size_t m = 0;
  // Blocks of kBlock even points: de-interleaved (padded with NaN, which is
  // out of range), transformed in a branch-free loop (vectorised, the same
  // double operations in the same order as point by point), then gathered.
  alignas(16) double ex[kBlock], ey[kBlock], ez[kBlock];
  alignas(16) double bxs[kBlock], bys[kBlock], bzs[kBlock];
  alignas(16) double oks[kBlock];  // 1 within range, else 0 (a double lane: SSE2 has no 64-bit mask conversion)
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i0 = 0; i0 < n; i0 += 2 * kBlock) {
    const std::size_t len = (n - i0 + 1) / 2 < kBlock ? (n - i0 + 1) / 2 : kBlock;  // even points in this block
    if (len == kBlock) {
      for (std::size_t j = 0; j < kBlock; ++j) {
        ex[j] = xs[i0 + 2 * j];
        ey[j] = ys[i0 + 2 * j];
        ez[j] = zs[i0 + 2 * j];
      }
    } else {
      for (std::size_t j = 0; j < kBlock; ++j) {
        ex[j] = j < len ? xs[i0 + 2 * j] : nan;
        ey[j] = j < len ? ys[i0 + 2 * j] : nan;
        ez[j] = j < len ? zs[i0 + 2 * j] : nan;
      }
    }
    for (std::size_t j = 0; j < kBlock; ++j) {  // every other point is plenty for three parameters
      const double px = ex[j], py = ey[j], pz = ez[j];
      const double d2 = px * px + py * py + pz * pz;
      bxs[j] = r0 * px + r1 * py + r2 * pz + t0;
      bys[j] = r3 * px + r4 * py + r5 * pz + t1;
      bzs[j] = r6 * px + r7 * py + r8 * pz + t2;
      oks[j] = (d2 >= rmin2) & (d2 <= rmax2) ? 1.0 : 0.0;
    }
    for (std::size_t j = 0; j < kBlock; ++j) {
      const double bx = bxs[j], by = bys[j], bz = bzs[j];
      // Written unconditionally, kept by advancing m (no branch on the range gate).
      gx[m] = bx;
      gy[m] = by;
      gz[m] = bz;
      const bool in_range = oks[j] != 0.0;
      m += static_cast<std::size_t>(in_range);
      if (in_range && !(std::abs(bz) > band)) q1.add(bx, by, bz);
    }
  }
  if (!solve(q1)) return;
  // Pass 2, from the first fit.
  const double a0 = ground_[0], b0 = ground_[1], c0 = ground_[2];
  Sums q2;
  for (std::size_t k = 0; k < m; ++k) {
    const double bx = gx[k], by = gy[k], bz = gz[k];
    if (std::abs(bz - (a0 * bx + b0 * by + c0)) > band) continue;
    q2.add(bx, by, bz);
  }
  solve(q2);
}

}  // namespace rt
