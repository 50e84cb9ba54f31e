#include "calibrate/ground_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

namespace rt::calibrate {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double wrap_deg(double a) {
  while (a > 180.0) a -= 360.0;
  while (a <= -180.0) a += 360.0;
  return a;
}

// Orients a plane so that the sensor (the origin) is on its positive side.
void orient(Plane& p) {
  if (p.d < 0) {
    for (double& c : p.n) c = -c;
    p.d = -p.d;
  }
}

// The hemisphere the hint asks for: the sign of n_z (n_z = cos p cos r).
bool hint_accepts(const Plane& p, const GroundFitOptions& o) {
  if (!o.roll_hint_deg) return true;
  const bool upright = std::abs(wrap_deg(*o.roll_hint_deg)) < 90.0;
  return upright ? p.n[2] > 0.0 : p.n[2] < 0.0;
}

// Least-squares plane through the points whose indices are given.
std::optional<Plane> fit_least_squares(const PointCloud& pc, const std::vector<std::size_t>& idx) {
  if (idx.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : idx) mean += Eigen::Vector3d(pc.x[i], pc.y[i], pc.z[i]);
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : idx) {
    const Eigen::Vector3d q = Eigen::Vector3d(pc.x[i], pc.y[i], pc.z[i]) - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector3d n = es.eigenvectors().col(0).normalized();  // smallest eigenvalue first
  Plane p;
  p.n = {n.x(), n.y(), n.z()};
  p.d = -n.dot(mean);
  orient(p);
  return p;
}

}  // namespace

MountingConfig mounting_from_plane(const Plane& p, double yaw_deg) {
  MountingConfig m;
  m.height = p.height();
  m.pitch_deg = std::asin(std::clamp(-p.n[0], -1.0, 1.0)) / kDeg;
  m.roll_deg = wrap_deg(std::atan2(p.n[1], p.n[2]) / kDeg);
  m.yaw_deg = yaw_deg;
  return m;
}

Plane plane_from_mounting(const MountingConfig& m) {
  const RigidTransform tf = sensor_to_base(m);
  // base z = r[6..8] . p_s + height: the last row of R is n.
  Plane p;
  p.n = {tf.r[6], tf.r[7], tf.r[8]};
  p.d = m.height;
  return p;
}

std::optional<FramePlane> fit_frame_plane(const PointCloud& pc, const GroundFitOptions& o, FrameRejections* rej,
                                          std::uint32_t seed) {
  // Candidate returns: within the range limits.
  std::vector<std::size_t> cand;
  cand.reserve(pc.size());
  const double r2min = o.min_range_m * o.min_range_m, r2max = o.max_range_m * o.max_range_m;
  for (std::size_t i = 0; i < pc.size(); ++i) {
    const double x = pc.x[i], y = pc.y[i], z = pc.z[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    const double r2 = x * x + y * y + z * z;
    if (r2 >= r2min && r2 <= r2max) cand.push_back(i);
  }
  if (cand.size() < std::max<std::size_t>(o.min_inliers, 3)) {
    if (rej) ++rej->too_few_points;
    return std::nullopt;
  }
  std::mt19937 rng(seed);
  std::vector<std::size_t> sample = cand;
  if (sample.size() > o.sample_points) {
    // Partial Fisher-Yates: the first sample_points entries are a uniform subsample.
    for (std::size_t i = 0; i < o.sample_points; ++i) {
      std::uniform_int_distribution<std::size_t> pick(i, sample.size() - 1);
      std::swap(sample[i], sample[pick(rng)]);
    }
    sample.resize(o.sample_points);
  }
  const double band2 = o.inlier_band_m * o.inlier_band_m;
  std::uniform_int_distribution<std::size_t> pick(0, sample.size() - 1);
  std::optional<Plane> best;
  double best_cost = 0;
  for (int it = 0; it < o.iterations; ++it) {
    const std::size_t a = sample[pick(rng)], b = sample[pick(rng)], c = sample[pick(rng)];
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d pa(pc.x[a], pc.y[a], pc.z[a]), pb(pc.x[b], pc.y[b], pc.z[b]), pcc(pc.x[c], pc.y[c], pc.z[c]);
    Eigen::Vector3d n = (pb - pa).cross(pcc - pa);
    const double len = n.norm();
    if (len < 1e-3) continue;  // nearly collinear (the cross product of two ~1 m edges)
    n /= len;
    Plane h;
    h.n = {n.x(), n.y(), n.z()};
    h.d = -n.dot(pa);
    orient(h);
    if (h.d < o.min_height_m || !hint_accepts(h, o)) continue;
    double cost = 0;
    std::size_t below = 0;
    for (std::size_t i : sample) {
      const double e = h.distance(pc.x[i], pc.y[i], pc.z[i]);
      cost += std::min(e * e, band2);
      below += e < -o.below_margin_m;
    }
    if (best && cost >= best_cost) continue;
    if (static_cast<double>(below) > o.max_below_fraction * static_cast<double>(sample.size())) continue;
    best = h;
    best_cost = cost;
  }
  if (!best) {
    if (rej) ++rej->no_ground;
    return std::nullopt;
  }
  // Refine: least squares on the inliers of all candidates, the band narrowing
  // to 3 x RMS.
  Plane plane = *best;
  double band = o.inlier_band_m;
  std::vector<std::size_t> in;
  double rms = 0;
  for (int pass = 0; pass < 4; ++pass) {
    in.clear();
    for (std::size_t i : cand) {
      if (std::abs(plane.distance(pc.x[i], pc.y[i], pc.z[i])) <= band) in.push_back(i);
    }
    const auto ls = fit_least_squares(pc, in);
    if (!ls) break;
    plane = *ls;
    double s2 = 0;
    for (std::size_t i : in) {
      const double e = plane.distance(pc.x[i], pc.y[i], pc.z[i]);
      s2 += e * e;
    }
    rms = std::sqrt(s2 / static_cast<double>(std::max<std::size_t>(in.size(), 1)));
    band = std::clamp(3.0 * rms, o.refine_min_band_m, o.inlier_band_m);
  }
  const double need = std::max(static_cast<double>(o.min_inliers), o.min_inlier_fraction * static_cast<double>(cand.size()));
  if (static_cast<double>(in.size()) < need || plane.d < o.min_height_m || !hint_accepts(plane, o)) {
    if (rej) ++rej->no_ground;
    return std::nullopt;
  }
  return FramePlane{.plane = plane, .inliers = in.size(), .rms_m = rms};
}

GroundLeveller::GroundLeveller(GroundFitOptions options) : o_(std::move(options)) {
  const std::size_t ranges = o_.range_edges_m.size() > 1 ? o_.range_edges_m.size() - 1 : 1;
  sectors_.resize(static_cast<std::size_t>(std::max(o_.azimuth_sectors, 1)) * ranges);
}

int GroundLeveller::sector_of(double xv, double yv) const {
  const int na = std::max(o_.azimuth_sectors, 1);
  const double w = 360.0 / na;
  // Sector k is centred on -180 + k w: sector na/2 is centred straight ahead.
  const double az = std::fmod(std::atan2(yv, xv) / kDeg + 180.0 + w / 2.0 + 360.0, 360.0);  // [0, 360)
  int ka = static_cast<int>(az / w);
  ka = std::clamp(ka, 0, na - 1);
  const double r = std::hypot(xv, yv);
  const auto& e = o_.range_edges_m;
  int kr = -1;
  for (std::size_t j = 0; j + 1 < e.size(); ++j) {
    if (r >= e[j] && r < e[j + 1]) kr = static_cast<int>(j);
  }
  if (kr < 0) return -1;
  return kr * na + ka;
}

bool GroundLeveller::add_frame(const PointCloud& pc) {
  ++frames_;
  const auto fp = fit_frame_plane(pc, o_, &rejected_, o_.seed + static_cast<std::uint32_t>(frames_));
  if (!fp) return false;
  planes_.push_back(*fp);
  // Residuals against this frame's own plane: the flatness of the ground, not the shake.
  const RigidTransform view = sensor_to_base(mounting_from_plane(fp->plane, 0.0));
  Moments mo;
  const double band = std::clamp(3.0 * fp->rms_m, o_.refine_min_band_m, o_.inlier_band_m);
  const double r2min = o_.min_range_m * o_.min_range_m, r2max = o_.max_range_m * o_.max_range_m;
  for (std::size_t i = 0; i < pc.size(); ++i) {
    const double x = pc.x[i], y = pc.y[i], z = pc.z[i];
    const double r2 = x * x + y * y + z * z;
    if (!(r2 >= r2min && r2 <= r2max)) continue;
    const double e = fp->plane.distance(x, y, z);
    if (std::abs(e) <= band) {
      mo.n += 1;
      mo.s[0] += x, mo.s[1] += y, mo.s[2] += z;
      mo.ss[0] += x * x, mo.ss[1] += x * y, mo.ss[2] += x * z, mo.ss[3] += y * y, mo.ss[4] += y * z, mo.ss[5] += z * z;
    }
    if (std::abs(e) > o_.sector_band_m) continue;
    const auto pv = view.apply(x, y, z);
    const int k = sector_of(pv[0], pv[1]);
    if (k < 0) continue;
    auto& s = sectors_[static_cast<std::size_t>(k)];
    ++s.n;
    s.sum += e;
    s.sum2 += e * e;
  }
  moments_.push_back(mo);
  return true;
}

LevelResult GroundLeveller::result() const {
  LevelResult r;
  r.frames = frames_;
  r.rejected = rejected_;
  r.mounting.yaw_deg = o_.yaw_deg;
  if (planes_.empty()) {
    r.reason = frames_ == 0 ? "no frames"
                            : "no ground plane in any of " + std::to_string(frames_) + " frames (" +
                                  std::to_string(rejected_.too_few_points) + " with too few returns in range, " +
                                  std::to_string(rejected_.no_ground) +
                                  " with no plane below the sensor holding enough returns with little beyond it)";
    return r;
  }
  // Median of each component, then drop the frames far from it.
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::array<std::vector<double>, 4> comp;
  for (const auto& f : planes_) {
    for (int j = 0; j < 3; ++j) comp[static_cast<std::size_t>(j)].push_back(f.plane.n[static_cast<std::size_t>(j)]);
    comp[3].push_back(f.plane.d);
  }
  Eigen::Vector3d med_n(median(comp[0]), median(comp[1]), median(comp[2]));
  med_n.normalize();
  const double med_d = median(comp[3]);
  std::vector<double> ang, dd;
  for (const auto& f : planes_) {
    ang.push_back(std::acos(std::clamp(med_n.dot(Eigen::Vector3d(f.plane.n[0], f.plane.n[1], f.plane.n[2])), -1.0, 1.0)));
    dd.push_back(std::abs(f.plane.d - med_d));
  }
  const double ang_lim = std::max(3.0 * 1.4826 * median(ang), 0.5 * kDeg);
  const double d_lim = std::max(3.0 * 1.4826 * median(dd), 0.05);
  Eigen::Vector3d sum_n = Eigen::Vector3d::Zero();
  double sum_d = 0;
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    if (ang[i] > ang_lim || dd[i] > d_lim) {
      ++r.frames_outliers;
      continue;
    }
    keep.push_back(i);
    const auto& p = planes_[i].plane;
    sum_n += Eigen::Vector3d(p.n[0], p.n[1], p.n[2]);
    sum_d += p.d;
  }
  const Eigen::Vector3d n = sum_n.normalized();
  r.plane.n = {n.x(), n.y(), n.z()};
  r.plane.d = sum_d / static_cast<double>(keep.size());
  r.mounting = mounting_from_plane(r.plane, o_.yaw_deg);
  r.frames_fitted = keep.size();
  // Residuals and the spread of the kept frames.
  double s2_own = 0, s2_comb = 0, nn = 0, vh = 0, vr = 0, vp = 0;
  for (std::size_t i : keep) {
    const auto& f = planes_[i];
    const auto& mo = moments_[i];
    const auto m = mounting_from_plane(f.plane, o_.yaw_deg);
    vh += (m.height - r.mounting.height) * (m.height - r.mounting.height);
    vr += std::pow(wrap_deg(m.roll_deg - r.mounting.roll_deg), 2);
    vp += (m.pitch_deg - r.mounting.pitch_deg) * (m.pitch_deg - r.mounting.pitch_deg);
    r.ground_points += f.inliers;
    s2_own += f.rms_m * f.rms_m * static_cast<double>(f.inliers);
    // sum (n.p + d)^2 over the frame's inliers from their moments.
    const auto& q = r.plane.n;
    const double quad = q[0] * q[0] * mo.ss[0] + 2 * q[0] * q[1] * mo.ss[1] + 2 * q[0] * q[2] * mo.ss[2] +
                        q[1] * q[1] * mo.ss[3] + 2 * q[1] * q[2] * mo.ss[4] + q[2] * q[2] * mo.ss[5];
    const double lin = q[0] * mo.s[0] + q[1] * mo.s[1] + q[2] * mo.s[2];
    s2_comb += quad + 2 * r.plane.d * lin + r.plane.d * r.plane.d * mo.n;
    nn += mo.n;
  }
  const double k = static_cast<double>(keep.size());
  r.height_sd_m = std::sqrt(vh / k);
  r.roll_sd_deg = std::sqrt(vr / k);
  r.pitch_sd_deg = std::sqrt(vp / k);
  r.ground_rms_m = std::sqrt(s2_own / std::max<double>(static_cast<double>(r.ground_points), 1.0));
  r.ground_rms_combined_m = std::sqrt(std::max(s2_comb, 0.0) / std::max(nn, 1.0));
  // Sectors (summed over every fitted frame, outliers included: their residual is against their own plane).
  const int na = std::max(o_.azimuth_sectors, 1);
  const double w = 360.0 / na;
  for (std::size_t s = 0; s < sectors_.size(); ++s) {
    const auto& ss = sectors_[s];
    if (ss.n == 0) continue;
    SectorResidual sr;
    const int ka = static_cast<int>(s) % na, kr = static_cast<int>(s) / na;
    sr.az_from_deg = wrap_deg(-180.0 + ka * w - w / 2.0);
    sr.az_to_deg = wrap_deg(-180.0 + ka * w + w / 2.0);
    sr.r_from_m = o_.range_edges_m[static_cast<std::size_t>(kr)];
    sr.r_to_m = o_.range_edges_m[static_cast<std::size_t>(kr) + 1];
    sr.points = ss.n;
    sr.mean_m = ss.sum / static_cast<double>(ss.n);
    sr.rms_m = std::sqrt(ss.sum2 / static_cast<double>(ss.n));
    sr.enough = ss.n >= o_.sector_min_points;
    r.sectors.push_back(sr);
  }
  r.ok = true;
  return r;
}

std::string level_report_yaml(const LevelResult& r, const std::string& source, const GroundFitOptions& o) {
  std::ostringstream s;
  char buf[512];
  s << "# roadside-calibrate: ground levelling of " << source << "\n";
  if (!r.ok) {
    s << "# NOT LEVELLED: " << r.reason << "\n";
    return s.str();
  }
  std::snprintf(buf, sizeof buf, "# frames %zu, fitted %zu, outliers %zu, without ground %zu (too few returns %zu)\n",
                r.frames, r.frames_fitted, r.frames_outliers, r.rejected.no_ground + r.rejected.too_few_points,
                r.rejected.too_few_points);
  s << buf;
  s << "# yaw is not observable from the ground: yaw_deg is the configured value, kept\n";
  s << "mounting:\n";
  std::snprintf(buf, sizeof buf, "  height: %.3f\n  roll_deg: %.3f\n  pitch_deg: %.3f\n  yaw_deg: %.3f\n", r.mounting.height,
                r.mounting.roll_deg, r.mounting.pitch_deg, r.mounting.yaw_deg);
  s << buf;
  s << "# levelling:\n";
  std::snprintf(buf, sizeof buf, "#   ground_points: %zu\n#   ground_rms_m: %.4f    # inliers to their frame's plane\n",
                r.ground_points, r.ground_rms_m);
  s << buf;
  std::snprintf(buf, sizeof buf, "#   ground_rms_combined_m: %.4f    # inliers to the combined plane (adds shake)\n",
                r.ground_rms_combined_m);
  s << buf;
  std::snprintf(buf, sizeof buf, "#   frame_spread: {height_m: %.4f, roll_deg: %.4f, pitch_deg: %.4f}    # sd of the per-frame fits\n",
                r.height_sd_m, r.roll_sd_deg, r.pitch_sd_deg);
  s << buf;
  std::snprintf(buf, sizeof buf, "#   sectors:    # azimuth in the sensor's view (0 ahead, + left) x distance from the pole; points within %.2f m of the plane\n",
                o.sector_band_m);
  s << buf;
  for (const auto& sr : r.sectors) {
    const std::string rto = sr.r_to_m > 1e6 ? std::string("inf") : std::to_string(static_cast<int>(sr.r_to_m));
    if (sr.enough) {
      std::snprintf(buf, sizeof buf, "#     - {az: [%.0f, %.0f], r: [%.0f, %s], points: %zu, mean_m: %+.4f, rms_m: %.4f}\n",
                    sr.az_from_deg, sr.az_to_deg, sr.r_from_m, rto.c_str(), sr.points, sr.mean_m, sr.rms_m);
    } else {
      std::snprintf(buf, sizeof buf, "#     - {az: [%.0f, %.0f], r: [%.0f, %s], points: %zu, too few points}\n", sr.az_from_deg,
                    sr.az_to_deg, sr.r_from_m, rto.c_str(), sr.points);
    }
    s << buf;
  }
  return s.str();
}

}  // namespace rt::calibrate
