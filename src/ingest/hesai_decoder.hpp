// Hesai point-cloud packets -> points; frames cut at a configurable azimuth.
//
// Layouts from the model user manuals: an optional pre-header (0xEE 0xFF,
// protocol version) and header (laser count, block count, distance unit,
// return count), then blocks of (u16 azimuth [0.01 deg], per channel u16
// distance, u8 reflectivity[, u8 confidence]), then a tail with the return
// mode, motor speed, UTC date-time and a microsecond timestamp. The
// Pandar40P has no header and flags each block with FF EE.
// Geometry from the angle-correction CSV (per channel elevation w and
// azimuth offset d [deg]); with the block azimuth a, clockwise seen from above:
//   x = r cos w cos(a + d),  y = -r cos w sin(a + d),  z = r sin w
// (x forward, y left, z up).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "ingest/scan_decoder.hpp"
#include "ingest/spin_scan.hpp"

namespace rt {

enum class HesaiModel : std::uint8_t { kPandar40P, kPandar64, kPandarQT64, kPandarQT128, kPandarXT16, kPandarXT32, kPandarXT32M };

HesaiModel hesai_model_from(const std::string& name);  // throws std::runtime_error on an unknown name
const char* hesai_model_name(HesaiModel m) noexcept;
std::size_t hesai_packet_bytes(HesaiModel m) noexcept;  // the size of one UDP data packet

struct HesaiCalibration {
  std::string origin;
  std::vector<double> elevation_deg;  // per channel
  std::vector<double> azimuth_deg;    // per channel azimuth offset
};

// Reads "Laser id,Elevation,Azimuth" / "Channel,Elevation,Azimuth" CSV; throws naming the file.
HesaiCalibration load_hesai_calibration(const std::string& path);
HesaiCalibration parse_hesai_calibration(const std::string& csv_text, const std::string& origin);

class HesaiDecoder final : public ScanDecoder {
 public:
  HesaiDecoder(HesaiModel model, HesaiCalibration calibration, SpinOptions options = {});

  std::optional<RefusalReason> feed(const std::uint8_t* data, std::size_t size, std::int64_t host_ns) noexcept override;
  bool pop_frame(Frame& out) noexcept override { return acc_.pop(out); }
  void flush() noexcept override;
  std::uint64_t packets_lost() const noexcept override { return spin_.lost(); }
  std::uint64_t packets_ignored() const noexcept override { return ignored_; }
  std::size_t max_points_per_frame() const noexcept override { return max_points_; }
  std::size_t memory_bytes() const noexcept override { return acc_.memory_bytes(); }
  // A new stream, with other options (cut azimuth, gates): the decoder
  // behaves as one just constructed with them, its buffers and tables kept.
  void restart(const SpinOptions& options) noexcept;
  std::string describe() const override;
  std::int64_t frame_due_host_ns() const noexcept override { return spin_.frame_due_host_ns(); }

  struct Layout {
    std::size_t size = 0;  // packet size [B] (without the optional 4 B sequence of the 40P)
    std::size_t body = 0;  // offset of the first block
    int lasers = 0, blocks = 0;
    std::size_t unit = 3;      // bytes per channel
    bool block_flag = false;   // blocks start with FF EE (Pandar40P)
    std::size_t ret_mode = 0;  // tail offsets [B from packet start]
    std::size_t utc = 0, stamp = 0;
    int year_base = 1900;
    float dist_unit_m = 0.004F;  // default when the header does not say
  };

 private:
  void finish_frame() noexcept;
  void promote_frame() noexcept;

  HesaiModel model_;
  HesaiCalibration cal_;
  SpinOptions opt_;
  Layout lay_;
  std::size_t max_points_ = 0;
  std::vector<float> cos_el_, sin_el_;
  std::vector<int> az_off_;  // [0.01 deg]
  SpinScan spin_;
  int last_az0_ = -1;  // first azimuth and stamp of the previous packet (duplicate check)
  std::uint32_t last_stamp_ = 0;
  std::uint64_t ignored_ = 0;

  FrameAccumulator acc_;
  std::uint32_t next_frame_id_ = 0;
  std::int64_t frame_t0_ns_ = 0;  // stamps of the current and the begun frame
  std::int64_t next_t0_ns_ = 0;
};

}  // namespace rt
