// Ouster sensor metadata: the parts of the sensor's JSON needed to decode its
// lidar packets into points (Ouster firmware user manual, "Sensor Data" and
// "Lidar Range to XYZ"). Both JSON layouts are read:
//   * the flat layout of firmware <= 2.3 and of the SDK's older tools
//     (beam_altitude_angles, data_format, lidar_to_sensor_transform at top level),
//     including the reduced files that hold only beam angles and lidar_mode;
//   * the nested layout of firmware 2.4 / 3.x (sensor_info, beam_intrinsics,
//     lidar_data_format, lidar_intrinsics, config_params).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rt {

enum class OusterProfile : std::uint8_t {
  kLegacy = 0,               // fw <= 2.1 layout: no packet header, 12 B pixels, status word per column
  kRng19Rfl8Sig16Nir16,      // single return, 12 B pixels
  kRng19Rfl8Sig16Nir16Dual,  // two returns, 16 B pixels
  kRng15Rfl8Nir8,            // low data rate, 4 B pixels, range in 8 mm units
};

const char* ouster_profile_name(OusterProfile p) noexcept;

struct OusterMetadata {
  std::string origin;         // file name or "<string>", for messages
  std::string prod_line;      // e.g. "OS-1-64"
  std::string serial;         // prod_sn, may be empty
  std::uint64_t init_id = 0;  // initialization_id, 0 if absent
  OusterProfile profile = OusterProfile::kLegacy;
  int columns_per_frame = 1024;  // W (from lidar_mode or data_format)
  double frame_rate_hz = 10.0;   // from lidar_mode
  int columns_per_packet = 16;
  int pixels_per_column = 64;                 // H
  std::array<int, 2> column_window{0, 1023};  // first, last measurement id sent (inclusive, may wrap)
  std::vector<double> beam_altitude_deg;      // H values [deg]
  std::vector<double> beam_azimuth_deg;       // H values [deg]
  std::vector<int> pixel_shift_by_row;        // H values (destaggering; not needed for xyz)
  // beam_to_lidar_transform (4x4 row-major, translation [mm]); when the file
  // has only lidar_origin_to_beam_origin_mm, element [3] holds it.
  std::array<double, 16> beam_to_lidar{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  // lidar_to_sensor_transform (4x4 row-major, translation [mm]).
  std::array<double, 16> lidar_to_sensor{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  int udp_port_lidar = 7502;

  // Columns of one frame that the sensor sends (the column window's width).
  int window_columns() const noexcept {
    return ((column_window[1] - column_window[0] + columns_per_frame) % columns_per_frame) + 1;
  }
  // Bytes of one lidar packet in this profile.
  std::size_t packet_size() const noexcept;
  int returns() const noexcept { return profile == OusterProfile::kRng19Rfl8Sig16Nir16Dual ? 2 : 1; }
};

// Parses metadata JSON text. `origin` names the source in error messages.
// Throws std::runtime_error naming the origin and the problem.
OusterMetadata parse_ouster_metadata(const std::string& json_text, const std::string& origin = "<string>");
// Reads and parses a metadata file; throws std::runtime_error naming the file.
OusterMetadata load_ouster_metadata(const std::string& path);

}  // namespace rt
