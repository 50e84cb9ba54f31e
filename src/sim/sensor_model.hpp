// The simulated lidar: an Ouster sensor (beam table, columns, the column
// window: 120 deg centred on the sensor's +x, or the full 360 deg), a Velodyne
// (VLP-16, VLP-32C) or a Hesai (Pandar64) spinning a full turn, and the ray of
// every (column, beam) pixel.
//
// Rays follow Ouster's published range -> xyz formula (firmware user manual,
// "Lidar Range to XYZ"), so that a decoder applying it to our ranges lands on
// the ray hit:
//   theta_e = 2 pi (1 - measurement_id / columns_per_frame)      encoder angle
//   theta_a = -2 pi beam_azimuth_angle / 360,  phi = 2 pi beam_altitude_angle / 360
//   n = lidar_origin_to_beam_origin_mm
//   x = (r - n) cos(theta_e + theta_a) cos(phi) + n cos(theta_e)
//   y = (r - n) sin(theta_e + theta_a) cos(phi) + n sin(theta_e)
//   z = (r - n) sin(phi)
// in the lidar frame [mm], then lidar_to_sensor_transform (4x4, mm) to the
// sensor frame, then rt::sensor_to_base() (core/mounting.hpp) to the base frame.
// So a ray starts at the beam origin n (cos theta_e, sin theta_e, 0) and a hit at
// distance d [mm] from it has range r = d + n.
//
// Velodyne and Hesai: a column is one firing sequence (VLP-16: 16 lasers,
// two columns a data block; VLP-32C: 32 lasers, one a block; Pandar64: 64
// channels, one a block), columns evenly spaced in time and azimuth over a
// turn, the azimuth a (deg, clockwise seen from above, 0 on the sensor's +x)
// of column m at the sequence's first firing being 180 + 360 m / N: a frame
// starts and ends behind the sensor (as an Ouster's turn, and where a replay
// cuts the frames: source.cut_azimuth_deg 180), so that what the sensor faces
// is not split between two turns. Lasers and
// channels have no offset from the sensor origin (zero dist/offset
// corrections), so a return at distance r lies at
//   Velodyne: a' = a + 360 t_fire / period - rot_correction   (t_fire: the
//             laser's firing time after its sequence's first, user manual's
//             timing table)
//   Hesai:    a' = a + azimuth offset of the channel (the decoder places every
//             channel of a block at the block's azimuth plus its offset)
//   x = r cos w cos a',  y = -r cos w sin a',  z = r sin w   (w: elevation)
// in the sensor frame: the decoders' formulas (ingest/velodyne_decoder.hpp,
// hesai_decoder.hpp) with their calibration files, which the simulator writes.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace rt::sim {

enum class Family : std::uint8_t { kOuster, kVelodyne, kHesai };

// Azimuth of the first firing of a Velodyne / Hesai turn [deg] (see above).
inline constexpr double kTurnStartDeg = 180.0;

struct SensorModel {
  std::string preset;
  Family family = Family::kOuster;
  std::string model;       // Velodyne / Hesai: the daemon's source.velodyne_model / hesai_model ("VLP16", "Pandar64")
  std::string prod_line;   // "OS-1-128", "OS-0-32", ... or "E1R-SIM"
  std::string lidar_mode;  // "1024x10"
  int columns_per_frame = 1024;
  int columns_per_packet = 16;
  int pixels_per_column = 128;
  int window_first = 341;             // first measurement id of the column window (inclusive)
  int window_last = 682;              // last (inclusive); no wrap-around (360 deg: 0 to columns_per_frame - 1)
  std::vector<double> altitude_deg;   // per beam, top beam first
  std::vector<double> azimuth_deg;    // per beam offset (Ouster: beam_azimuth_angles; Velodyne: rot_correction;
                                      // Hesai: the angle file's azimuth) [deg]
  std::vector<std::int64_t> fire_ns;  // Velodyne: per beam firing time after its sequence's first firing [ns]; else 0
  std::vector<int> pixel_shift_by_row;
  double origin_to_beam_mm = 15.806;
  std::array<double, 16> lidar_to_sensor{-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1};  // row-major, mm
  double frame_rate_hz = 10.0;
  std::int64_t column_period_ns = 0;  // Velodyne: the firing sequence period [ns] (a frame is N of them); 0 = period / N
  int columns_per_block = 1;          // Velodyne / Hesai: firing sequences per data block
  int blocks_per_packet = 0;          // Velodyne / Hesai
  double distance_unit_mm = 1.0;      // ranges are multiples of this (Velodyne 2 or 4 mm, Hesai 4 mm)
  double max_range_m = 30.0;
  double min_range_m = 0.5;
  UdpProfile profile = UdpProfile::kRng19Rfl8Sig16Nir16;
  std::uint64_t serial = 0;
  std::uint32_t init_id = 0;
  int udp_port_lidar = 7502;
  int udp_port_imu = 7503;

  bool spinning() const noexcept { return family != Family::kOuster; }
  int window_columns() const noexcept { return window_last - window_first + 1; }
  int pixels_per_frame() const noexcept { return window_columns() * pixels_per_column; }
  // Time from the rotation start to column m [ns]: columns are evenly spaced over a frame period.
  std::int64_t column_offset_ns(int measurement_id) const noexcept;
  std::int64_t frame_period_ns() const noexcept;
  // Encoder angle of measurement id m [rad], Ouster convention.
  double encoder_angle(int measurement_id) const noexcept;
};

// The preset named in the scenario, with the scenario's window, columns and
// range/rate/profile/serial. Throws std::runtime_error on an unknown preset or
// a window or column count the preset does not have.
SensorModel make_sensor_model(const SensorSpec& spec);
bool is_sensor_preset(const std::string& name) noexcept;
std::string sensor_preset_names();  // "e1r, os1-32, ..." for messages
// A preset of a spinning Velodyne or Hesai (a full turn only, window_deg 360).
bool is_spinning_preset(const std::string& name) noexcept;

// The sensor file the daemon reads with the capture (source.metadata): its
// name in the output folder ("metadata.json", "calibration.yaml",
// "angle_correction.csv") and its text: the Ouster metadata JSON, the Velodyne
// calibration YAML (ROS velodyne_pointcloud format, angles in radians), or the
// Hesai angle-correction CSV ("Laser id,Elevation,Azimuth", degrees).
std::string sensor_file_name(const SensorModel& m);
std::string sensor_file_text(const SensorModel& m);

// The metadata JSON ("current" nested format: sensor_info, beam_intrinsics,
// lidar_intrinsics, lidar_data_format, config_params) a real Ouster parser reads.
std::string metadata_json(const SensorModel& m);

// Ray of one pixel in the SENSOR frame [m]: origin and unit direction.
struct Ray {
  std::array<double, 3> origin;
  std::array<double, 3> dir;
};
Ray pixel_ray_sensor(const SensorModel& m, int measurement_id, int beam) noexcept;

// Azimuth of a pixel's ray, Velodyne / Hesai convention (a' above) [deg].
double spin_azimuth_deg(const SensorModel& m, int measurement_id, int beam) noexcept;

// Ouster's range -> xyz (sensor frame, [m]) for one pixel: what a decoder does.
std::array<double, 3> ouster_xyz_sensor(const SensorModel& m, int measurement_id, int beam, std::uint32_t range_mm) noexcept;

}  // namespace rt::sim
