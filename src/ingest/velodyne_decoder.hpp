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
// time (manual's timing tables). With SpinOptions::ros_compatible_azimuth the
// azimuths follow the ROS driver and nebula instead: VLP-16 and VLS-128
// interpolate as they do; VLP-32C and HDL-32E take the block's azimuth for
// every laser of the block (their decoders do not interpolate).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "ingest/scan_decoder.hpp"
#include "ingest/spin_scan.hpp"

namespace rt {

enum class VelodyneModel : std::uint8_t { kVLP16, kVLP32C, kHDL32E, kVLS128 };

// Parses "VLP16" / "VLP-16", "VLP32C", "HDL32E", "VLS128"; throws std::runtime_error otherwise.
VelodyneModel velodyne_model_from(const std::string& name);
const char* velodyne_model_name(VelodyneModel m) noexcept;
int velodyne_lasers(VelodyneModel m) noexcept;

// Firing time of a block's slot after the block's first firing [us], by the
// user manual's timing table: slot 0..31 of a block (VLS-128: bank * 32 + j,
// 0..127; VLP-16: two 16-laser sequences), and the time from one block's
// firings to the next block's (a new azimuth) [us].
double velodyne_slot_time_us(VelodyneModel m, int slot) noexcept;
double velodyne_block_period_us(VelodyneModel m) noexcept;

struct VelodyneLaser {
  double rot_correction = 0.0;   // [rad]
  double vert_correction = 0.0;  // [rad]
  double dist_correction = 0.0;  // [m]
  double vert_offset = 0.0;      // [m]
  double horiz_offset = 0.0;     // [m]
};

struct VelodyneCalibration {
  std::string origin;
  std::vector<VelodyneLaser> lasers;   // indexed by laser_id
  double distance_resolution = 0.002;  // [m] as the file says (VLS-128 files are known to be wrong; see decoder)
};

// Reads the ROS velodyne_pointcloud YAML; throws std::runtime_error naming the file.
VelodyneCalibration load_velodyne_calibration(const std::string& path);
VelodyneCalibration parse_velodyne_calibration(const std::string& yaml_text, const std::string& origin);


// The block decode is built for AVX2 too where the compiler targets x86-64.
#if defined(__x86_64__) && defined(__GNUC__)
#define RT_VELODYNE_AVX2 1
#else
#define RT_VELODYNE_AVX2 0
#endif

class VelodyneDecoder final : public ScanDecoder {
 public:
  VelodyneDecoder(VelodyneModel model, VelodyneCalibration calibration, SpinOptions options = {});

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

  // The AVX2 build of the block decode, when the CPU has it (default); off
  // selects the baseline build (tests compare the two).
  void use_avx2(bool on) noexcept { avx2_ = on && RT_VELODYNE_AVX2 && avx2_supported(); }
  static bool avx2_supported() noexcept;

 private:
  void finish_frame() noexcept;
  void promote_frame() noexcept;

  VelodyneModel model_;
  VelodyneCalibration cal_;
  SpinOptions opt_;
  int lasers_ = 16;
  float resolution_ = 0.002F;  // [m]
  std::size_t max_points_ = 0;
  struct LaserTable {
    float cos_rot, sin_rot, cos_vert, sin_vert, dist_corr, vert_off, horiz_off;
    float rot_units;           // rot_correction [0.01 deg]
    float vert_sin, vert_cos;  // vert_off * sin_vert, vert_off * cos_vert
  };
  // A block's 32 slots decoded, before they are assigned to a frame.
  struct Slots {
    int fire_az[32];        // firing azimuth [0.01 deg]
    int ac[32];             // corrected azimuth [0.01 deg]: the frame of the point
    int bin[32];            // its completeness bin (SpinScan::Hot::bin)
    std::int32_t keep[32];  // 1: a return inside the range and field-of-view gates
    float x[32], y[32], z[32], intensity[32];
  };
  template <bool RosRot>
  void decode_block(const std::uint8_t* data, const std::uint8_t* twin, int slot0, int base, int diff, Slots& o) noexcept;
  template <bool RosRot, bool Wide>
  void decode_block_impl(const std::uint8_t* data, const std::uint8_t* twin, int slot0, int base, int diff, Slots& o) noexcept;
#if RT_VELODYNE_AVX2
  template <bool RosRot>
  void decode_block_avx2(const std::uint8_t* data, const std::uint8_t* twin, int slot0, int base, int diff, Slots& o) noexcept;
  void write_block_avx2(const Slots& o, int slot0, std::uint32_t tb_ns, const std::uint32_t* off_ns,
                        FrameAccumulator::Writer& w) noexcept;
#endif
  void write_run(const Slots& o, int slot0, std::int64_t fire0_us, const std::int32_t* fire_off, int j0, int j1,
                 FrameAccumulator::Writer& w) noexcept;
  void write_checked(const Slots& o, int slot0, std::int64_t fire0_us, const std::int32_t* fire_off, int j0, int j1) noexcept;
  static std::uint32_t offset_ns(std::int64_t fire, std::int64_t t0) noexcept;

  std::vector<LaserTable> lt_;
  // The laser tables by slot index (bank * 32 + j; VLP-16: j, laser j % 16).
  struct SlotTable {
    std::array<float, 128> rot_units, dist_corr, cos_rot, sin_rot, cos_vert, sin_vert, vert_sin, vert_cos, horiz_off;
    std::array<std::uint16_t, 128> ring;
  };
  SlotTable st_{};
  SpinScan spin_;
  bool ros_rot_ = false;       // fold rot_correction into the rounded azimuth (nebula VLS-128)
  bool ros_block_az_ = false;  // every laser at its block's azimuth (ROS driver / nebula VLP-32C, HDL-32E)
  int last_az0_ = -1;          // first azimuth and stamp of the previous packet (duplicate check)
  std::uint32_t last_ts_us_ = 0;
  std::uint64_t ignored_ = 0;
  std::array<float, 128> slot_us_{}, slot_frac_{};  // per (bank, slot): firing time [us], share of a sequence
  double sequence_us_ = 55.296;                     // [us]
  std::array<std::int32_t, 12 * 128> fire_off_{};   // per (firing sequence of the block, slot): firing time after the stamp [us]
  std::int32_t fire_off_max_ = 0;
  std::array<std::uint32_t, 12 * 128> fire_off_ns_{};  // fire_off_ [ns]
  bool avx2_ = false;

  FrameAccumulator acc_;
  std::uint32_t next_frame_id_ = 0;
  int last_diff_ = 0;             // azimuth step between firing sequences [0.01 deg]
  std::int64_t frame_t0_us_ = 0;  // time of the frame's first point [us, past the hour]
  std::int64_t next_t0_us_ = 0;
  int last_fire_az_ = -1;  // the firing azimuth last given to spin_.advance()  // the same for the frame begun near the cut
};

}  // namespace rt
