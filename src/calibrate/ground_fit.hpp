// Levelling: the sensor's height, roll and pitch from the ground it sees.
//
// Each frame's ground is fitted robustly in the sensor frame (MSAC on a
// subsample, then least squares on the inliers, twice with a narrowing band);
// the frames' planes are combined by their median-filtered mean, which averages
// out a pole's shake. A plane n . p_s + h = 0 (n the unit up vector in the sensor
// frame, pointing from the ground to the sensor) fixes the last row of
// Ry(pitch) Rx(roll) (core/mounting.hpp): n = (-sin p, cos p sin r, cos p cos r),
// so pitch = asin(-n_x) in [-90, 90] and roll = atan2(n_y, n_z) in (-180, 180].
// Yaw leaves n unchanged: it cannot be recovered from the ground and is kept as
// configured.
//
// Which side of a plane is "up" is fixed by the sensor being above the ground.
// What cannot be told from one plane alone is a ground below from a ceiling
// above (an upright sensor under a ceiling sees the same plane as an upside-down
// one over a floor): a roll hint (the configured roll) picks the hemisphere,
// |roll| < 90 (sensor's z axis up) or |roll| > 90 (upside down). Without a hint
// both hemispheres are fitted: the one with the more support wins, and when
// the other holds a plane too (a room: floor and ceiling) the result says so.
//
// A ground is a plane at least min_height below the sensor, within max_tilt of
// the sensor's z axis (up or down), holding min_inlier_fraction of the returns
// in range, with at most max_below_fraction of them beyond it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/mounting.hpp"
#include "core/point_cloud.hpp"

namespace rt::calibrate {

struct GroundFitOptions {
  double min_range_m = 1.0;           // returns nearer are ignored (the pole, the housing)
  double max_range_m = 80.0;          // returns farther are ignored
  std::size_t sample_points = 6000;   // MSAC runs on this many points a frame
  int iterations = 400;               // MSAC hypotheses a frame
  double inlier_band_m = 0.12;        // MSAC inlier distance
  double refine_min_band_m = 0.04;    // least-squares band: 3 x RMS clamped to [min, inlier_band]
  double min_height_m = 1.0;          // a plane nearer the sensor is not the ground (a bench, a table, a roof)
  double max_tilt_deg = 50.0;         // angle of the ground's normal from the sensor's z axis (+ or -)
  double below_margin_m = 0.5;        // returns this far beyond the plane count as "below the ground"
  double max_below_fraction = 0.05;   // a ground has at most this fraction of returns below it
  double min_inlier_fraction = 0.05;  // of the sampled points, for a frame's plane to count
  std::size_t min_inliers = 200;
  // The combined plane must agree with (be found in) this fraction of the
  // frames that had enough returns: a ground does not come and go.
  double min_frame_fraction = 0.5;
  // A ground whose 90th-percentile distance from the pole is nearer than this
  // is reported with a warning (a room's floor or ceiling, a table).
  double warn_extent_m = 8.0;
  // none = no hint; otherwise the configured roll [deg]: |hint| < 90 wants the
  // sensor's z axis up, |hint| >= 90 upside down.
  std::optional<double> roll_hint_deg;
  double yaw_deg = 0.0;  // kept as configured (not observable)
  // Sectors of the residual report: azimuth in the sensor's view (base frame
  // turned by -yaw, 0 = straight ahead) x horizontal distance from the pole.
  int azimuth_sectors = 8;
  std::vector<double> range_edges_m{0.0, 10.0, 20.0, 40.0, 1e9};
  double sector_band_m = 0.3;  // points within this of the plane count in a sector
  std::size_t sector_min_points = 50;
  std::uint32_t seed = 1;
};

// A plane in the sensor frame: n . p + d = 0, |n| = 1, n pointing from the
// ground to the sensor, so d = h > 0 is the sensor's height and distance() a
// point's height above the plane (its base-frame z).
struct Plane {
  std::array<double, 3> n{0, 0, 1};
  double d = 0.0;
  double height() const noexcept { return d; }
  double distance(double x, double y, double z) const noexcept { return n[0] * x + n[1] * y + n[2] * z + d; }
};

struct FramePlane {
  Plane plane;
  std::size_t inliers = 0;  // after the least-squares refinement, of the frame's candidate points
  double rms_m = 0.0;       // RMS distance of the inliers
};

// Why a frame gave no plane, counted.
struct FrameRejections {
  std::size_t too_few_points = 0;  // fewer candidate returns than min_inliers
  std::size_t no_ground = 0;       // no plane that can be the ground (GroundFitOptions)
};

struct SectorResidual {
  double az_from_deg = 0, az_to_deg = 0;  // in the sensor's view; 0 = ahead, + = left
  double r_from_m = 0, r_to_m = 0;        // horizontal distance from the pole's foot
  std::size_t points = 0;
  double mean_m = 0;    // mean signed offset above the plane
  double rms_m = 0;     // RMS offset from the plane
  bool enough = false;  // points >= sector_min_points
};

struct LevelResult {
  bool ok = false;
  std::string reason;               // why not, when !ok
  MountingConfig mounting;          // height, roll, pitch fitted; yaw as configured
  Plane plane;                      // the combined plane (sensor frame)
  std::size_t frames = 0;           // frames offered
  std::size_t frames_fitted = 0;    // frames whose plane entered the mean
  std::size_t frames_outliers = 0;  // planes rejected as far from the median
  FrameRejections rejected;
  std::size_t ground_points = 0;     // inlier returns over all fitted frames
  double ground_rms_m = 0;           // RMS of the inliers' distances to their frame's plane
  double ground_rms_combined_m = 0;  // ... to the combined plane (includes shake)
  // Spread of the per-frame fits (standard deviation): shake, a moving sensor.
  double height_sd_m = 0, roll_sd_deg = 0, pitch_sd_deg = 0;
  std::vector<SectorResidual> sectors;
  // Horizontal distance from the pole's foot within which half / 90 % of the
  // ground points lie: how much of the view the plane spans.
  double ground_r50_m = 0, ground_r90_m = 0;
  // Azimuth span of the ground in the sensor's view: 10 deg bins holding at
  // least 0.5 % of the ground points, times 10.
  double ground_azimuth_span_deg = 0;
  // No roll hint: the best plane of the other hemisphere (a ceiling for a
  // floor), when there is one. `ambiguous` when it holds at least a quarter of
  // the chosen plane's support: then give the hint.
  std::size_t opposite_frames = 0, opposite_points = 0;
  double opposite_height_m = 0;
  bool ambiguous = false;
  std::vector<std::string> warnings;
};

// The mounting (height, roll, pitch) of the up vector n and height h; yaw as given.
MountingConfig mounting_from_plane(const Plane& p, double yaw_deg);
// The ground plane in the sensor frame of a mounting (the inverse of mounting_from_plane).
Plane plane_from_mounting(const MountingConfig& m);

// Fits one frame's ground. Returns nullopt when there is none (see rejections).
std::optional<FramePlane> fit_frame_plane(const PointCloud& points, const GroundFitOptions& o,
                                          FrameRejections* rejections = nullptr, std::uint32_t seed = 1);

// Accumulates frames and combines them.
class GroundLeveller {
 public:
  explicit GroundLeveller(GroundFitOptions options);
  // Fits the frame's ground and keeps its plane and the residual sums. True
  // when the frame gave a plane.
  bool add_frame(const PointCloud& points);
  LevelResult result() const;
  std::size_t frames() const noexcept { return frames_; }

 private:
  struct SectorSums {
    std::size_t n = 0;
    double sum = 0, sum2 = 0;
  };
  // Second-moment sums of a kept frame's inliers (sensor frame) so the
  // combined plane's residual can be computed without the points.
  struct Moments {
    double n = 0;
    std::array<double, 3> s{};
    std::array<double, 6> ss{};  // xx xy xz yy yz zz
  };
  struct Kept {
    FramePlane fp;
    Moments mo;
    std::vector<SectorSums> sectors;
    std::vector<float> ground_r;            // horizontal distances of a subsample of the inliers
    std::array<std::size_t, 36> az_bins{};  // inliers per 10 deg of view azimuth
  };
  int sector_of(double xv, double yv) const;
  Kept keep(const PointCloud& pc, const FramePlane& fp) const;
  GroundFitOptions o_;
  std::size_t frames_ = 0;
  FrameRejections rejected_[2];
  std::vector<Kept> kept_[2];  // [0] sensor upright (n_z > 0), [1] upside down
};

// The config fragment: a `mounting:` section the daemon's loader accepts, the
// residuals as comments. `source` names what was levelled.
std::string level_report_yaml(const LevelResult& r, const std::string& source, const GroundFitOptions& o);

}  // namespace rt::calibrate

namespace rt::calibrate {

// Drift of the mounting while the daemon runs: one frame's ground now and
// then against the plane of the mounting in use. The median of the last
// `window` checks beyond a limit (tilt between the normals, or height) is a
// drift: a knock that tilted the head, a pole that sags.
class DriftMonitor {
 public:
  DriftMonitor(const MountingConfig& in_use, GroundFitOptions options, double tilt_limit_deg, double height_limit_m,
               std::size_t window = 5);
  struct Check {
    bool fitted = false;   // the frame gave a ground plane
    double tilt_deg = 0;   // this frame's ground against the mounting's
    double height_m = 0;   // fitted minus configured height
    bool drifted = false;  // the median of the window beyond a limit
    bool changed = false;  // drifted differs from the previous check's
    double median_tilt_deg = 0, median_height_m = 0;
  };
  Check check(const PointCloud& frame);
  std::uint64_t events() const noexcept { return events_; }  // checks that turned drifted on
  bool drifted() const noexcept { return drifted_; }

 private:
  Plane expected_;
  GroundFitOptions o_;
  double tilt_limit_deg_, height_limit_m_;
  std::size_t window_;
  std::vector<double> tilts_, heights_;  // the last `window` fitted checks
  std::uint32_t checks_ = 0;
  std::uint64_t events_ = 0;
  bool drifted_ = false;
};

}  // namespace rt::calibrate
