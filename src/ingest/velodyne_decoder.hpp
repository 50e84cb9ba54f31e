// Velodyne data packets -> points; frames cut at a configurable azimuth.
//
// Packet (VLP-16 / VLP-32C / HDL-32E / VLS-128 user manuals): 1206 B = 12
// firing blocks of 100 B (u16 flag 0xFFEE -- VLS-128: 0xFFEE/DD/CC/BB for its
// four laser banks --, u16 azimuth [0.01 deg], 32 x (u16 distance, u8
// reflectivity)) + u32 timestamp [us past the hour] + return mode + product id.
// Geometry per laser from the calibration YAML (ROS velodyne_pointcloud
// format): with r = raw * resolution + dist_correction, the angle
// a = azimuth - rot_correction, vertical angle w:
//   xy = r cos w - vert_offset sin w
//   x = xy cos a + horiz_offset sin a,  y = -(xy sin a - horiz_offset cos a),
//   z = r sin w + vert_offset cos w      (x forward, y left, z up)
// The azimuth of each firing is interpolated between blocks by its firing
// time (manual's timing tables).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "ingest/scan_decoder.hpp"

namespace rt {

enum class VelodyneModel : std::uint8_t { kVLP16, kVLP32C, kHDL32E, kVLS128 };

// Parses "VLP16" / "VLP-16", "VLP32C", "HDL32E", "VLS128"; throws std::runtime_error otherwise.
VelodyneModel velodyne_model_from(const std::string& name);
const char* velodyne_model_name(VelodyneModel m) noexcept;
int velodyne_lasers(VelodyneModel m) noexcept;

struct VelodyneLaser {
  double rot_correction = 0.0;    // [rad]
  double vert_correction = 0.0;   // [rad]
  double dist_correction = 0.0;   // [m]
  double vert_offset = 0.0;       // [m]
  double horiz_offset = 0.0;      // [m]
};

struct VelodyneCalibration {
  std::string origin;
  std::vector<VelodyneLaser> lasers;  // indexed by laser_id
  double distance_resolution = 0.002;  // [m] as the file says (VLS-128 files are known to be wrong; see decoder)
};

// Reads the ROS velodyne_pointcloud YAML; throws std::runtime_error naming the file.
VelodyneCalibration load_velodyne_calibration(const std::string& path);
VelodyneCalibration parse_velodyne_calibration(const std::string& yaml_text, const std::string& origin);

struct SpinOptions {
  double cut_azimuth_deg = 0.0;  // [deg] a frame ends where the firing azimuth crosses this
  double min_range_m = 0.0;      // [m]
  double max_range_m = 1000.0;   // [m]
  double fov_min_deg = 0.0;      // [deg] keep points whose azimuth lies in [min, max] (wrapping when min > max)
  double fov_max_deg = 360.0;    // [deg]
  // Velodyne: interpolate firing azimuths like the ROS velodyne driver and
  // nebula (step to the raw next block) instead of by the manual's timing.
  bool ros_compatible_azimuth = false;
};

class VelodyneDecoder final : public ScanDecoder {
 public:
  VelodyneDecoder(VelodyneModel model, VelodyneCalibration calibration, SpinOptions options = {});

  std::optional<RefusalReason> feed(const std::uint8_t* data, std::size_t size, std::int64_t host_ns) noexcept override;
  bool pop_frame(Frame& out) noexcept override { return acc_.pop(out); }
  void flush() noexcept override;
  std::uint64_t packets_lost() const noexcept override { return lost_; }
  std::uint64_t packets_ignored() const noexcept override { return 0; }
  std::size_t max_points_per_frame() const noexcept override { return max_points_; }
  std::string describe() const override;

 private:
  void finish_frame() noexcept;
  bool in_fov(int a) const noexcept {
    return fov_min_ <= fov_max_ ? (a >= fov_min_ && a <= fov_max_) : (a >= fov_min_ || a <= fov_max_);
  }

  VelodyneModel model_;
  VelodyneCalibration cal_;
  SpinOptions opt_;
  int lasers_ = 16;
  float resolution_ = 0.002F;  // [m]
  std::size_t max_points_ = 0;
  std::vector<float> cos_az_, sin_az_;  // 36000 entries, 0.01 deg steps
  struct LaserTable {
    float cos_rot, sin_rot, cos_vert, sin_vert, dist_corr, vert_off, horiz_off;
  };
  std::vector<LaserTable> lt_;
  int cut_ = 0, fov_min_ = 0, fov_max_ = 36000;  // [0.01 deg]
  float min_r_ = 0.0F, max_r_ = 1000.0F;

  FrameAccumulator acc_;
  std::uint32_t next_frame_id_ = 0;
  int prev_phase_ = -1;          // firing azimuth of the last point relative to the cut [0.01 deg]
  int last_diff_ = 0;            // azimuth step between firing sequences [0.01 deg]
  int prev_packet_az_ = -1;      // first azimuth of the previous packet
  int packet_span_ = 0;          // typical azimuth advance per packet [0.01 deg]
  // 1-deg azimuth bins fired in the current frame: completeness = fired / bins in the field of view.
  std::array<std::uint8_t, 360> bins_{};
  int fov_bins_ = 0;
  std::int64_t frame_t0_us_ = 0; // packet time of the frame's first point [us, past the hour]
  std::uint64_t lost_ = 0;
};

}  // namespace rt
