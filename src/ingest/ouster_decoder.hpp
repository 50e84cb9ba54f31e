// Ouster lidar packets -> points, frames assembled by frame id.
//
// Packet layouts and the range -> xyz formula follow the Ouster firmware user
// manual ("Lidar Data Format", "Lidar Range to XYZ Lookup Table"):
//   theta_e = 2 pi (1 - measurement_id / W)            encoder angle of the column
//   theta_a = -2 pi beam_azimuth / 360,  phi = 2 pi beam_altitude / 360
//   n = |beam origin| (beam_to_lidar translation), d = r - n
//   x = d cos(theta_e + theta_a) cos(phi) + bx cos(theta_e)
//   y = d sin(theta_e + theta_a) cos(phi) + bx sin(theta_e)
//   z = d sin(phi) + bz
// then the lidar -> sensor transform; millimetres until the final * 1e-3.
#pragma once

#include <cstdint>
#include <vector>

#include "ingest/ouster_metadata.hpp"
#include "ingest/scan_decoder.hpp"

namespace rt {

struct OusterDecodeOptions {
  bool second_return = true;  // DUAL profile: emit the second return as a point too
};

class OusterDecoder final : public ScanDecoder {
 public:
  explicit OusterDecoder(OusterMetadata metadata, OusterDecodeOptions options = {});

  std::optional<RefusalReason> feed(const std::uint8_t* data, std::size_t size, std::int64_t host_ns) noexcept override;
  bool pop_frame(Frame& out) noexcept override { return acc_.pop(out); }
  void flush() noexcept override;
  std::uint64_t packets_lost() const noexcept override { return lost_; }
  std::uint64_t packets_ignored() const noexcept override { return ignored_; }
  std::size_t max_points_per_frame() const noexcept override { return max_points_; }
  std::size_t memory_bytes() const noexcept override { return acc_.memory_bytes(); }
  std::string describe() const override;
  // After the last column taken, the window's columns still to come at the
  // metadata's column rate (90 % of the time: a lower bound).
  std::int64_t frame_due_host_ns() const noexcept override;

  const OusterMetadata& metadata() const noexcept { return md_; }

  // Sensor-frame xyz [m] of range r [mm] at (beam, measurement id), the
  // formula above; exposed so tests can check geometry against the metadata.
  void xyz(int beam, int measurement_id, double range_mm, float& x, float& y, float& z) const noexcept;

 private:
  void finish_frame() noexcept;
  // The points of one column (pixels at px, returns per pixel), by the per-beam tables below.
  template <int Returns, class Pixel> void column(const std::uint8_t* px, int mid, std::uint32_t t_ns, Pixel pixel) noexcept;

  OusterMetadata md_;
  OusterDecodeOptions opt_;
  int w_ = 0, h_ = 0, cpp_ = 0;
  std::size_t col_bytes_ = 0, px_bytes_ = 0, header_bytes_ = 0, packet_bytes_ = 0;
  std::size_t max_points_ = 0;
  // Lookup tables: per column the encoder angle, per beam the azimuth offset and altitude.
  std::vector<float> cos_enc_, sin_enc_;
  std::vector<float> cos_az_, sin_az_, cos_alt_, sin_alt_;
  float bx_ = 0.0F, bz_ = 0.0F, n_ = 0.0F;  // beam origin [mm]
  float r_[9]{}, t_[3]{};                   // lidar -> sensor, translation [mm]
  // Per beam, the sensor-frame direction [m per mm of d = range - |beam origin|] as
  // D = cos(theta_e) * dc + sin(theta_e) * ds + d0 (lidar -> sensor and 1e-3 folded in).
  // Nine coefficient rows of h beams each: xc xs x0 yc ys y0 zc zs z0.
  std::vector<float> dir_;
  std::vector<float> dx_, dy_, dz_;  // one column's directions per beam (scratch)

  FrameAccumulator acc_;
  std::vector<std::uint8_t> seen_;  // measurement ids received in the current frame
  int received_ = 0;
  std::int64_t first_ts_ = 0;  // sensor stamp of the frame's first column [ns]
  bool have_finished_ = false;
  std::uint16_t finished_id_ = 0;  // frame id of the last finished frame
  std::uint64_t lost_ = 0, ignored_ = 0;
  int last_mid_ = -1;              // measurement id of the last column taken
  std::int64_t last_host_ns_ = 0;  // its packet's host time
  std::int64_t column_ns_ = 0;     // nominal time between columns [ns]
};

}  // namespace rt
