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

// Within the tilt limit of the sensor's z axis, and in the hemisphere the hint
// asks for: the sign of n_z (n_z = cos p cos r).
bool attitude_accepts(const Plane& p, const GroundFitOptions& o) {
  if (std::abs(p.n[2]) < std::cos(o.max_tilt_deg * kDeg)) return false;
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
    if (h.d < o.min_height_m || !attitude_accepts(h, o)) continue;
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
  if (static_cast<double>(in.size()) < need || plane.d < o.min_height_m || !attitude_accepts(plane, o)) {
    if (rej) ++rej->no_ground;
    return std::nullopt;
  }
  return FramePlane{.plane = plane, .inliers = in.size(), .rms_m = rms};
}

GroundLeveller::GroundLeveller(GroundFitOptions options) : o_(std::move(options)) {}

int GroundLeveller::sector_of(double xv, double yv) const {
  const int na = std::max(o_.azimuth_sectors, 1);
  const double w = 360.0 / na;
  // Sector k is centred on -180 + k w: sector na/2 is centred straight ahead.
  const double az = std::fmod(std::atan2(yv, xv) / kDeg + 180.0 + w / 2.0 + 360.0, 360.0);  // [0, 360)
  const int ka = std::clamp(static_cast<int>(az / w), 0, na - 1);
  const double r = std::hypot(xv, yv);
  const auto& e = o_.range_edges_m;
  for (std::size_t j = 0; j + 1 < e.size(); ++j) {
    if (r >= e[j] && r < e[j + 1]) return static_cast<int>(j) * na + ka;
  }
  return -1;
}

GroundLeveller::Kept GroundLeveller::keep(const PointCloud& pc, const FramePlane& fp) const {
  Kept k;
  k.fp = fp;
  const std::size_t ranges = o_.range_edges_m.size() > 1 ? o_.range_edges_m.size() - 1 : 1;
  k.sectors.resize(static_cast<std::size_t>(std::max(o_.azimuth_sectors, 1)) * ranges);
  // Residuals against this frame's own plane: the flatness of the ground, not the shake.
  const RigidTransform view = sensor_to_base(mounting_from_plane(fp.plane, 0.0));
  const double band = std::clamp(3.0 * fp.rms_m, o_.refine_min_band_m, o_.inlier_band_m);
  const double r2min = o_.min_range_m * o_.min_range_m, r2max = o_.max_range_m * o_.max_range_m;
  std::size_t nth = 0;
  for (std::size_t i = 0; i < pc.size(); ++i) {
    const double x = pc.x[i], y = pc.y[i], z = pc.z[i];
    const double r2 = x * x + y * y + z * z;
    if (!(r2 >= r2min && r2 <= r2max)) continue;
    const double e = fp.plane.distance(x, y, z);
    if (std::abs(e) > std::max(band, o_.sector_band_m)) continue;
    const auto pv = view.apply(x, y, z);
    if (std::abs(e) <= band) {
      auto& mo = k.mo;
      mo.n += 1;
      mo.s[0] += x, mo.s[1] += y, mo.s[2] += z;
      mo.ss[0] += x * x, mo.ss[1] += x * y, mo.ss[2] += x * z, mo.ss[3] += y * y, mo.ss[4] += y * z, mo.ss[5] += z * z;
      if (nth++ % 16 == 0) k.ground_r.push_back(static_cast<float>(std::hypot(pv[0], pv[1])));
      const double az = std::atan2(pv[1], pv[0]) / kDeg + 180.0;  // [0, 360]
      ++k.az_bins[static_cast<std::size_t>(std::clamp(static_cast<int>(az / 10.0), 0, 35))];
    }
    if (std::abs(e) > o_.sector_band_m) continue;
    const int s = sector_of(pv[0], pv[1]);
    if (s < 0) continue;
    auto& ss = k.sectors[static_cast<std::size_t>(s)];
    ++ss.n;
    ss.sum += e;
    ss.sum2 += e * e;
  }
  return k;
}

bool GroundLeveller::add_frame(const PointCloud& pc) {
  ++frames_;
  const auto seed = o_.seed + static_cast<std::uint32_t>(frames_);
  bool any = false;
  for (int h = 0; h < 2; ++h) {
    GroundFitOptions o = o_;
    if (o_.roll_hint_deg) {
      // Only the hinted hemisphere.
      if ((std::abs(wrap_deg(*o_.roll_hint_deg)) >= 90.0) != (h == 1)) continue;
    } else {
      o.roll_hint_deg = h == 0 ? 0.0 : 180.0;
    }
    const auto fp = fit_frame_plane(pc, o, &rejected_[h], seed);
    if (!fp) continue;
    kept_[h].push_back(keep(pc, *fp));
    any = true;
  }
  return any;
}

LevelResult GroundLeveller::result() const {
  LevelResult r;
  r.frames = frames_;
  r.mounting.yaw_deg = o_.yaw_deg;
  // The hemisphere with the more ground points (with a hint, the hinted one).
  std::size_t support[2] = {0, 0};
  for (int h = 0; h < 2; ++h) {
    for (const auto& k : kept_[h]) support[h] += k.fp.inliers;
  }
  const int h = support[1] > support[0] ? 1 : 0;
  const auto& kept = kept_[h];
  r.rejected = rejected_[h];
  if (o_.roll_hint_deg && kept.empty()) r.rejected = rejected_[std::abs(wrap_deg(*o_.roll_hint_deg)) >= 90.0 ? 1 : 0];
  if (kept.empty()) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "no ground plane in any of %zu frames (%zu with fewer than %zu returns in range; %zu with no plane at least "
                  "%.1f m below the sensor, within %.0f deg of its z axis%s, holding %.0f %% of the returns in range with at "
                  "most %.0f %% of them beyond it)",
                  frames_, r.rejected.too_few_points, o_.min_inliers, r.rejected.no_ground, o_.min_height_m, o_.max_tilt_deg,
                  o_.roll_hint_deg
                      ? (std::abs(wrap_deg(*o_.roll_hint_deg)) >= 90.0 ? " pointing down (roll hint)" : " pointing up (roll hint)")
                      : "",
                  100.0 * o_.min_inlier_fraction, 100.0 * o_.max_below_fraction);
    r.reason = frames_ == 0 ? "no frames" : buf;
    return r;
  }
  const auto& other = kept_[1 - h];
  if (!other.empty()) {
    r.opposite_frames = other.size();
    r.opposite_points = support[1 - h];
    std::vector<double> hs;
    for (const auto& k : other) hs.push_back(k.fp.plane.d);
    std::nth_element(hs.begin(), hs.begin() + static_cast<std::ptrdiff_t>(hs.size() / 2), hs.end());
    r.opposite_height_m = hs[hs.size() / 2];
    r.ambiguous = 4 * support[1 - h] >= support[h];
  }
  // Median of each component, then drop the frames far from it.
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::array<std::vector<double>, 4> comp;
  for (const auto& k : kept) {
    for (std::size_t j = 0; j < 3; ++j) comp[j].push_back(k.fp.plane.n[j]);
    comp[3].push_back(k.fp.plane.d);
  }
  Eigen::Vector3d med_n(median(comp[0]), median(comp[1]), median(comp[2]));
  med_n.normalize();
  const double med_d = median(comp[3]);
  std::vector<double> ang, dd;
  for (const auto& k : kept) {
    const auto& n = k.fp.plane.n;
    ang.push_back(std::acos(std::clamp(med_n.dot(Eigen::Vector3d(n[0], n[1], n[2])), -1.0, 1.0)));
    dd.push_back(std::abs(k.fp.plane.d - med_d));
  }
  const double ang_lim = std::max(3.0 * 1.4826 * median(ang), 0.5 * kDeg);
  const double d_lim = std::max(3.0 * 1.4826 * median(dd), 0.05);
  Eigen::Vector3d sum_n = Eigen::Vector3d::Zero();
  double sum_d = 0;
  std::vector<std::size_t> use;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (ang[i] > ang_lim || dd[i] > d_lim) {
      ++r.frames_outliers;
      continue;
    }
    use.push_back(i);
    const auto& p = kept[i].fp.plane;
    sum_n += Eigen::Vector3d(p.n[0], p.n[1], p.n[2]);
    sum_d += p.d;
  }
  const std::size_t eligible = frames_ - std::min(frames_, r.rejected.too_few_points);
  if (static_cast<double>(use.size()) < o_.min_frame_fraction * static_cast<double>(eligible)) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "no stable ground: a plane agreeing with the others in only %zu of the %zu frames with enough returns "
                  "(%zu without a plane, %zu far from the median plane; %.0f %% needed)",
                  use.size(), eligible, r.rejected.no_ground, r.frames_outliers, 100.0 * o_.min_frame_fraction);
    r.reason = buf;
    r.frames_fitted = use.size();
    return r;
  }
  const Eigen::Vector3d n = sum_n.normalized();
  r.plane.n = {n.x(), n.y(), n.z()};
  r.plane.d = sum_d / static_cast<double>(use.size());
  r.mounting = mounting_from_plane(r.plane, o_.yaw_deg);
  r.frames_fitted = use.size();
  // Residuals, the spread of the kept frames and the sectors.
  const std::size_t ranges = o_.range_edges_m.size() > 1 ? o_.range_edges_m.size() - 1 : 1;
  const int na = std::max(o_.azimuth_sectors, 1);
  std::vector<SectorSums> sectors(static_cast<std::size_t>(na) * ranges);
  std::vector<float> radii;
  std::array<std::size_t, 36> az_bins{};
  double s2_own = 0, s2_comb = 0, nn = 0, vh = 0, vr = 0, vp = 0;
  for (std::size_t i : use) {
    const auto& k = kept[i];
    const auto m = mounting_from_plane(k.fp.plane, o_.yaw_deg);
    vh += (m.height - r.mounting.height) * (m.height - r.mounting.height);
    vr += std::pow(wrap_deg(m.roll_deg - r.mounting.roll_deg), 2);
    vp += (m.pitch_deg - r.mounting.pitch_deg) * (m.pitch_deg - r.mounting.pitch_deg);
    r.ground_points += k.fp.inliers;
    s2_own += k.fp.rms_m * k.fp.rms_m * static_cast<double>(k.fp.inliers);
    // sum (n.p + d)^2 over the frame's inliers, from their moments.
    const auto& q = r.plane.n;
    const auto& mo = k.mo;
    const double quad = q[0] * q[0] * mo.ss[0] + 2 * q[0] * q[1] * mo.ss[1] + 2 * q[0] * q[2] * mo.ss[2] +
                        q[1] * q[1] * mo.ss[3] + 2 * q[1] * q[2] * mo.ss[4] + q[2] * q[2] * mo.ss[5];
    const double lin = q[0] * mo.s[0] + q[1] * mo.s[1] + q[2] * mo.s[2];
    s2_comb += quad + 2 * r.plane.d * lin + r.plane.d * r.plane.d * mo.n;
    nn += mo.n;
    for (std::size_t s = 0; s < sectors.size(); ++s) {
      sectors[s].n += k.sectors[s].n;
      sectors[s].sum += k.sectors[s].sum;
      sectors[s].sum2 += k.sectors[s].sum2;
    }
    radii.insert(radii.end(), k.ground_r.begin(), k.ground_r.end());
    for (std::size_t b = 0; b < az_bins.size(); ++b) az_bins[b] += k.az_bins[b];
  }
  std::size_t az_total = 0;
  for (auto c : az_bins) az_total += c;
  for (auto c : az_bins) r.ground_azimuth_span_deg += (200 * c >= az_total && c > 0) ? 10.0 : 0.0;
  const double cnt = static_cast<double>(use.size());
  r.height_sd_m = std::sqrt(vh / cnt);
  r.roll_sd_deg = std::sqrt(vr / cnt);
  r.pitch_sd_deg = std::sqrt(vp / cnt);
  r.ground_rms_m = std::sqrt(s2_own / std::max<double>(static_cast<double>(r.ground_points), 1.0));
  r.ground_rms_combined_m = std::sqrt(std::max(s2_comb, 0.0) / std::max(nn, 1.0));
  if (!radii.empty()) {
    std::sort(radii.begin(), radii.end());
    r.ground_r50_m = radii[radii.size() / 2];
    r.ground_r90_m = radii[std::min(radii.size() - 1, radii.size() * 9 / 10)];
  }
  const double w = 360.0 / na;
  for (std::size_t s = 0; s < sectors.size(); ++s) {
    const auto& ss = sectors[s];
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
  if (r.ground_r90_m < o_.warn_extent_m) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the plane reaches only %.1f m from the pole (90 %% of its points): a near-field scene "
                  "(a room's floor or ceiling, a table?): check that it is the ground",
                  r.ground_r90_m);
    r.warnings.emplace_back(buf);
  }
  if (r.ambiguous) {
    r.warnings.emplace_back(
        "the other hemisphere holds a plane too (a ceiling over a floor, or the other way round): pass the "
        "configured roll (--roll-hint, --config) to choose");
  }
  r.ok = true;
  return r;
}

std::string level_report_yaml(const LevelResult& r, const std::string& source, const GroundFitOptions& o) {
  std::ostringstream s;
  const auto put = [&s](const char* fmt, auto... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, args...);
    s << buf;
  };
  s << "# roadside-calibrate: ground levelling of " << source << "\n";
  if (!r.ok) {
    s << "# NOT LEVELLED: " << r.reason << "\n";
    return s.str();
  }
  put("# frames %zu, fitted %zu, outliers %zu, without ground %zu (too few returns %zu)\n", r.frames, r.frames_fitted,
      r.frames_outliers, r.rejected.no_ground + r.rejected.too_few_points, r.rejected.too_few_points);
  for (const auto& w : r.warnings) s << "# WARNING: " << w << "\n";
  if (r.opposite_frames > 0) {
    put("# the other hemisphere: a plane %.3f m from the sensor with %zu points in %zu frames\n", r.opposite_height_m,
        r.opposite_points, r.opposite_frames);
  }
  s << "# yaw is not observable from the ground: yaw_deg is the configured value, kept\n";
  s << "mounting:\n";
  put("  height: %.4f\n  roll_deg: %.4f\n  pitch_deg: %.4f\n  yaw_deg: %.4f\n", r.mounting.height, r.mounting.roll_deg,
      r.mounting.pitch_deg, r.mounting.yaw_deg);
  s << "# levelling:\n";
  put("#   ground_points: %zu\n#   ground_rms_m: %.4f    # inliers to their frame's plane\n", r.ground_points, r.ground_rms_m);
  put("#   ground_rms_combined_m: %.4f    # inliers to the combined plane (adds shake)\n", r.ground_rms_combined_m);
  put("#   ground_extent_m: {r50: %.1f, r90: %.1f}    # horizontal distance from the pole's foot of half / 90 %% of the ground "
      "points\n",
      r.ground_r50_m, r.ground_r90_m);
  put("#   ground_azimuth_span_deg: %.0f    # 10 deg bins of the view holding 0.5 %% of the ground points or more\n",
      r.ground_azimuth_span_deg);
  put("#   frame_spread: {height_m: %.4f, roll_deg: %.4f, pitch_deg: %.4f}    # sd of the per-frame fits\n", r.height_sd_m,
      r.roll_sd_deg, r.pitch_sd_deg);
  put("#   sectors:    # azimuth in the sensor's view (0 ahead, + left) x distance from the pole; points within %.2f m of the "
      "plane\n",
      o.sector_band_m);
  for (const auto& sr : r.sectors) {
    const std::string rto = sr.r_to_m > 1e6 ? std::string("inf") : std::to_string(static_cast<int>(sr.r_to_m));
    put("#     - {az: [%.0f, %.0f], r: [%.0f, %s], points: %zu", sr.az_from_deg, sr.az_to_deg, sr.r_from_m, rto.c_str(), sr.points);
    if (sr.enough) {
      put(", mean_m: %+.4f, rms_m: %.4f}\n", sr.mean_m, sr.rms_m);
    } else {
      s << ", too few points}\n";
    }
  }
  return s.str();
}

}  // namespace rt::calibrate

namespace rt::calibrate {

DriftMonitor::DriftMonitor(const MountingConfig& in_use, GroundFitOptions options, double tilt_limit_deg, double height_limit_m,
                           std::size_t window)
    : expected_(plane_from_mounting(in_use)),
      o_(std::move(options)),
      tilt_limit_deg_(tilt_limit_deg),
      height_limit_m_(height_limit_m),
      window_(std::max<std::size_t>(window, 1)) {
  o_.roll_hint_deg = in_use.roll_deg;
}

DriftMonitor::Check DriftMonitor::check(const PointCloud& frame) {
  Check c;
  const auto fp = fit_frame_plane(frame, o_, nullptr, o_.seed + ++checks_);
  c.drifted = drifted_;
  if (!fp) return c;
  c.fitted = true;
  const auto& n = fp->plane.n;
  const auto& e = expected_.n;
  const double dot = std::clamp(n[0] * e[0] + n[1] * e[1] + n[2] * e[2], -1.0, 1.0);
  c.tilt_deg = std::acos(dot) / kDeg;
  c.height_m = fp->plane.d - expected_.d;
  tilts_.push_back(c.tilt_deg);
  heights_.push_back(c.height_m);
  if (tilts_.size() > window_) {
    tilts_.erase(tilts_.begin());
    heights_.erase(heights_.begin());
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  c.median_tilt_deg = median(tilts_);
  c.median_height_m = median(heights_);
  // Decided on a full window only, so one odd frame at start does not report.
  const bool now =
      tilts_.size() == window_ && (c.median_tilt_deg > tilt_limit_deg_ || std::abs(c.median_height_m) > height_limit_m_);
  c.changed = now != drifted_;
  if (now && !drifted_) ++events_;
  drifted_ = now;
  c.drifted = now;
  return c;
}

}  // namespace rt::calibrate
