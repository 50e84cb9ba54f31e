#include "ingest/velodyne_decoder.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "ingest/bytes.hpp"

namespace rt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kPacketBytes = 1206;
constexpr std::size_t kBlockBytes = 100;
constexpr int kBlocks = 12;
constexpr int kFull = SpinScan::kFull;

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw std::runtime_error("Velodyne calibration " + origin + ": " + what);
}

int wrap(int a) noexcept { return SpinScan::wrap(a); }

// Firing time of slot j (0..31) of a block after the block's start [us], and
// the time between firing sequences [us] (user manuals' timing tables).
struct Timing {
  double slot_us[32];
  double sequence_us;  // one firing sequence = the azimuth step between (distinct) blocks
  bool two_sequences;  // VLP-16: a block holds two 16-laser sequences
};

Timing timing_of(VelodyneModel m) noexcept {
  Timing t{};
  switch (m) {
    case VelodyneModel::kVLP16:
      // 16 lasers every 2.304 us, a sequence every 55.296 us, two sequences per block.
      for (int j = 0; j < 32; ++j) t.slot_us[j] = (j / 16) * 55.296 + (j % 16) * 2.304;
      t.sequence_us = 110.592;
      t.two_sequences = true;
      break;
    case VelodyneModel::kVLP32C:
      // Lasers fire in pairs every 2.304 us; a sequence takes 55.296 us.
      for (int j = 0; j < 32; ++j) t.slot_us[j] = (j / 2) * 2.304;
      t.sequence_us = 55.296;
      break;
    case VelodyneModel::kHDL32E:
      // One laser every 1.152 us; a sequence takes 46.080 us.
      for (int j = 0; j < 32; ++j) t.slot_us[j] = j * 1.152;
      t.sequence_us = 46.08;
      break;
    case VelodyneModel::kVLS128:
      // 8 lasers per firing group, a group every 2.665 us, a sequence every 53.3 us;
      // the bank offset (32 lasers per bank) is added by the caller.
      for (int j = 0; j < 32; ++j) t.slot_us[j] = (j / 8) * 2.665;
      t.sequence_us = 53.3;
      break;
  }
  return t;
}

}  // namespace

VelodyneModel velodyne_model_from(const std::string& name) {
  std::string n;
  for (char c : name)
    if (c != '-' && c != '_' && c != ' ') n += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (n == "VLP16" || n == "PUCK") return VelodyneModel::kVLP16;
  if (n == "VLP32C" || n == "VLP32") return VelodyneModel::kVLP32C;
  if (n == "HDL32E" || n == "HDL32") return VelodyneModel::kHDL32E;
  if (n == "VLS128" || n == "ALPHAPRIME") return VelodyneModel::kVLS128;
  throw std::runtime_error("Velodyne model '" + name + "' not supported (VLP16, VLP32C, HDL32E, VLS128)");
}

const char* velodyne_model_name(VelodyneModel m) noexcept {
  switch (m) {
    case VelodyneModel::kVLP16: return "VLP-16";
    case VelodyneModel::kVLP32C: return "VLP-32C";
    case VelodyneModel::kHDL32E: return "HDL-32E";
    case VelodyneModel::kVLS128: return "VLS-128";
  }
  return "?";
}

int velodyne_lasers(VelodyneModel m) noexcept {
  return m == VelodyneModel::kVLP16 ? 16 : (m == VelodyneModel::kVLS128 ? 128 : 32);
}

VelodyneCalibration parse_velodyne_calibration(const std::string& text, const std::string& origin) {
  VelodyneCalibration cal;
  cal.origin = origin;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const std::exception& e) {
    fail(origin, std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap() || !root["lasers"] || !root["lasers"].IsSequence()) fail(origin, "no 'lasers' list (is this a velodyne_pointcloud calibration?)");
  try {
    const auto lasers = root["lasers"];
    int n = static_cast<int>(lasers.size());
    if (root["num_lasers"]) n = root["num_lasers"].as<int>();
    if (n < 1 || n > 128 || static_cast<std::size_t>(n) != lasers.size()) {
      fail(origin, "num_lasers " + std::to_string(n) + " does not match the " + std::to_string(lasers.size()) + " entries of 'lasers'");
    }
    cal.lasers.resize(static_cast<std::size_t>(n));
    std::vector<bool> seen(static_cast<std::size_t>(n), false);
    for (const auto& l : lasers) {
      if (!l["laser_id"] || !l["vert_correction"]) fail(origin, "a laser entry lacks laser_id or vert_correction");
      const int id = l["laser_id"].as<int>();
      if (id < 0 || id >= n || seen[static_cast<std::size_t>(id)]) fail(origin, "laser_id " + std::to_string(id) + " out of range or repeated");
      seen[static_cast<std::size_t>(id)] = true;
      auto get = [&](const char* k) { return l[k] ? l[k].as<double>() : 0.0; };
      VelodyneLaser& v = cal.lasers[static_cast<std::size_t>(id)];
      v.rot_correction = get("rot_correction");
      v.vert_correction = get("vert_correction");
      v.dist_correction = get("dist_correction");
      v.vert_offset = get("vert_offset_correction");
      v.horiz_offset = get("horiz_offset_correction");
      if (std::abs(v.vert_correction) > kPi / 2 || std::abs(v.rot_correction) > kPi) {
        fail(origin, "laser " + std::to_string(id) + ": angle out of range (angles must be radians)");
      }
    }
    if (root["distance_resolution"]) cal.distance_resolution = root["distance_resolution"].as<double>();
  } catch (const YAML::Exception& e) {
    fail(origin, std::string("bad field: ") + e.what());
  }
  return cal;
}

VelodyneCalibration load_velodyne_calibration(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("Velodyne calibration " + path + ": cannot open the file");
  std::string text;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  return parse_velodyne_calibration(text, path);
}

VelodyneDecoder::VelodyneDecoder(VelodyneModel model, VelodyneCalibration calibration, SpinOptions options)
    : model_(model), cal_(std::move(calibration)), opt_(options), spin_(options) {
  lasers_ = velodyne_lasers(model_);
  if (static_cast<int>(cal_.lasers.size()) != lasers_) {
    fail(cal_.origin, "holds " + std::to_string(cal_.lasers.size()) + " lasers, the " + velodyne_model_name(model_) +
                          " has " + std::to_string(lasers_));
  }
  // Distance unit: VLP-16 / HDL-32E 2 mm, VLP-32C and VLS-128 4 mm (manuals). The
  // shipped VLS128.yaml says 0.007, which no firmware uses, so the model decides.
  resolution_ = (model_ == VelodyneModel::kVLS128 || model_ == VelodyneModel::kVLP32C) ? 0.004F : 0.002F;
  for (const auto& l : cal_.lasers) {
    lt_.push_back({static_cast<float>(std::cos(l.rot_correction)), static_cast<float>(std::sin(l.rot_correction)),
                   static_cast<float>(std::cos(l.vert_correction)), static_cast<float>(std::sin(l.vert_correction)),
                   static_cast<float>(l.dist_correction), static_cast<float>(l.vert_offset),
                   static_cast<float>(l.horiz_offset), static_cast<float>(l.rot_correction * 18000.0 / kPi)});
  }
  // Dual return doubles the points of a revolution; 10 % slack for slow rotation.
  const std::size_t per_rev = model_ == VelodyneModel::kVLS128 ? 128 * 1900 : static_cast<std::size_t>(lasers_) * 2 * 2000;
  max_points_ = per_rev * 2 + per_rev / 5;
  // Frames are cut per channel (spin_scan.hpp): corrected azimuth = firing azimuth - rot_correction.
  int lo = 0, hi = 0;
  for (std::size_t i = 0; i < lt_.size(); ++i) {
    const int off = -static_cast<int>(std::lround(lt_[i].rot_units));
    lo = i == 0 ? off : std::min(lo, off);
    hi = i == 0 ? off : std::max(hi, off);
  }
  spin_.set_channel_offsets(lo, hi);
  const auto span = static_cast<std::size_t>(spin_.channel_offset_span()) + 100U;
  acc_.set_capacity(max_points_, std::min(max_points_, max_points_ * span / static_cast<std::size_t>(kFull) + 2U * 128U * 12U));
  ros_rot_ = opt_.ros_compatible_azimuth && model_ == VelodyneModel::kVLS128;
  // Firing time of each slot after its block [us], and as a share of a firing sequence.
  const Timing tm = timing_of(model_);
  sequence_us_ = tm.sequence_us;
  for (int k = 0; k < 128; ++k) {
    double slot = tm.slot_us[k % 32];
    if (model_ == VelodyneModel::kVLS128) {
      // Firing group g = laser / 8; groups 8..15 follow a one-group maintenance gap.
      const int g = k / 8;
      slot = (g + g / 8) * 2.665;
    }
    slot_us_[static_cast<std::size_t>(k)] = static_cast<float>(slot);
    slot_frac_[static_cast<std::size_t>(k)] = static_cast<float>(slot / tm.sequence_us);
  }
}

std::string VelodyneDecoder::describe() const {
  return std::string("Velodyne ") + velodyne_model_name(model_) + " (" + cal_.origin + "), cut at " +
         std::to_string(opt_.cut_azimuth_deg) + " deg";
}

void VelodyneDecoder::finish_frame() noexcept {
  if (!acc_.active()) return;
  acc_.finish(spin_.completeness());
}

// The current frame ends; the one begun near the cut becomes current.
void VelodyneDecoder::promote_frame() noexcept {
  acc_.promote(spin_.completeness());
  spin_.promote_bins();
  frame_t0_us_ = next_t0_us_;
}

void VelodyneDecoder::flush() noexcept { finish_frame(); }

std::optional<RefusalReason> VelodyneDecoder::feed(const std::uint8_t* d, std::size_t size, std::int64_t host_ns) noexcept {
  if (d == nullptr || size < kPacketBytes) return RefusalReason::kTooShort;
  if (size != kPacketBytes) return RefusalReason::kWrongSize;
  int az[kBlocks];
  int bank[kBlocks];
  for (int b = 0; b < kBlocks; ++b) {
    const std::uint8_t* blk = d + static_cast<std::size_t>(b) * kBlockBytes;
    const std::uint16_t flag = bytes::u16_be(blk);  // the bytes FF EE on the wire
    if (model_ == VelodyneModel::kVLS128) {
      // Banks of 32 lasers: 0xFFEE lasers 0-31, 0xFFDD 32-63, 0xFFCC 64-95, 0xFFBB 96-127.
      if (flag == 0xFFEE) bank[b] = 0;
      else if (flag == 0xFFDD) bank[b] = 1;
      else if (flag == 0xFFCC) bank[b] = 2;
      else if (flag == 0xFFBB) bank[b] = 3;
      else return RefusalReason::kBadHeader;
    } else {
      if (flag != 0xFFEE) return RefusalReason::kBadHeader;
      bank[b] = 0;
    }
    az[b] = bytes::u16(blk + 2);
    if (az[b] >= kFull) return RefusalReason::kBadField;
  }
  const std::uint32_t ts_us = bytes::u32(d + 1200);
  if (ts_us >= 3600U * 1000000U) return RefusalReason::kBadField;
  // A duplicated packet (same first azimuth and stamp as the previous) adds nothing.
  if (az[0] == last_az0_ && ts_us == last_ts_us_) {
    ++ignored_;
    return std::nullopt;
  }
  last_az0_ = az[0];
  last_ts_us_ = ts_us;
  const double sequence_us = sequence_us_;

  spin_.packet(az[0]);

  // Azimuth of each block and the step used to interpolate its firings. By
  // the manual: the block's own azimuth and the step to the next firing
  // sequence (the next block with another azimuth). In the ROS/nebula-
  // compatible mode, as those drivers compute it (their clouds are the
  // references): single return, the step to the raw next block and none for
  // the last block; dual return, even blocks interpolate to the next pair,
  // odd blocks take the next pair's azimuth with no interpolation, and the
  // last pair gets none.
  const bool dual = d[1204] == 0x39;
  int ros_last = 0;
  for (int b = 0; b < kBlocks; ++b) {
    int base = az[b];
    int diff = 0;
    if (opt_.ros_compatible_azimuth) {
      const int step = dual ? 2 : 1;
      if (dual && b > 0) base = az[std::min(b + 1, kBlocks - 1)];
      if (b < kBlocks - step) {
        diff = wrap(az[b + step] - base);
        ros_last = diff;
      } else {
        diff = (!dual && b == kBlocks - 1) ? 0 : ros_last;
      }
      if (diff > 500) diff = 0;  // a gap or restart inside the packet
    } else {
      int nb = b + 1;
      while (nb < kBlocks && az[nb] == az[b]) ++nb;
      diff = nb < kBlocks ? wrap(az[nb] - az[b]) : last_diff_;
      if (diff <= 0 || diff > 500) {
        diff = last_diff_;  // a bad step (gap, restart): keep the last good one
      } else {
        last_diff_ = diff;
      }
    }
    int seq = 0;
    for (int k = 1; k <= b; ++k)
      if (az[k] != az[k - 1]) ++seq;
    const double block_us = seq * sequence_us;
    const std::uint8_t* blk = d + static_cast<std::size_t>(b) * kBlockBytes;
    // Dual return: the blocks of a pair repeat each other when the sensor saw
    // one echo only; the repeat is one point, kept from the first block.
    const std::uint8_t* twin = (dual && (b % 2) == 1 && az[b - 1] == az[b]) ? blk - kBlockBytes : nullptr;
    for (int j = 0; j < 32; ++j) {
      const int slot_index = model_ == VelodyneModel::kVLP16 ? j : bank[b] * 32 + j;
      const int laser = model_ == VelodyneModel::kVLP16 ? (j % 16) : slot_index;
      const float slot = slot_us_[static_cast<std::size_t>(slot_index)];
      const float shift = static_cast<float>(diff) * slot_frac_[static_cast<std::size_t>(slot_index)];
      const int a = wrap(base + static_cast<int>(shift + 0.5F));
      const LaserTable& L = lt_[static_cast<std::size_t>(laser)];
      // The corrected azimuth, rounded to 0.01 deg: it decides the frame of
      // the point (cut per channel, spin_scan.hpp). nebula's VLS-128 decoder
      // also computes the point from it and filters the field of view by it.
      // (Rounded half up like lround: the float sum is exact in double, shifted positive by a turn.)
      const int ac = wrap(static_cast<int>(static_cast<double>(static_cast<float>(base) + shift - L.rot_units) + (kFull + 0.5)) - kFull);
      const std::int64_t fire_us = static_cast<std::int64_t>(ts_us) + static_cast<std::int64_t>(block_us + slot);
      if (a != last_fire_az_) {  // the lasers of a firing group share it; a repeat cannot cut
        last_fire_az_ = a;
        const SpinScan::Step step = spin_.advance(a);
        if (step.finish_pending) promote_frame();
        if (step.begin) {
          acc_.begin_next(next_frame_id_++, 0, host_ns);
          next_t0_us_ = fire_us;
        }
        if (step.finish) promote_frame();
      }
      const bool next = spin_.in_next(ac);
      spin_.mark(ac, next);
      const std::uint8_t* px = blk + 4 + static_cast<std::size_t>(j) * 3;
      const std::uint16_t raw = bytes::u16(px);
      if (raw == 0) continue;
      if (twin != nullptr && bytes::u16(twin + 4 + static_cast<std::size_t>(j) * 3) == raw) continue;
      const float r = static_cast<float>(raw) * resolution_ + L.dist_corr;
      if (!spin_.in_range(r)) continue;
      float cr, sr;
      if (ros_rot_) {
        if (!spin_.in_fov(ac)) continue;
        cr = spin_.cos(ac);
        sr = spin_.sin(ac);
      } else {
        if (!spin_.in_fov(a)) continue;
        // cos/sin(a - rot) by the angle-difference identities on the tables.
        const float ca = spin_.cos(a), sa = spin_.sin(a);
        cr = ca * L.cos_rot + sa * L.sin_rot;
        sr = sa * L.cos_rot - ca * L.sin_rot;
      }
      const float xy = r * L.cos_vert - L.vert_off * L.sin_vert;
      const float x = xy * cr + L.horiz_off * sr;
      const float y = -(xy * sr - L.horiz_off * cr);
      const float z = r * L.sin_vert + L.vert_off * L.cos_vert;
      std::int64_t t = fire_us - (next ? next_t0_us_ : frame_t0_us_);
      if (t < 0) t += 3600LL * 1000000LL;  // the hour rolled over inside the frame
      const auto t_ns = static_cast<std::uint32_t>(std::min<std::int64_t>(t * 1000, 0xFFFFFFFFLL));
      if (next) {
        acc_.add_next(x, y, z, static_cast<float>(px[2]), static_cast<std::uint16_t>(laser), t_ns);
      } else {
        acc_.add(x, y, z, static_cast<float>(px[2]), static_cast<std::uint16_t>(laser), t_ns);
      }
    }
  }
  acc_.touch(host_ns);
  return std::nullopt;
}

}  // namespace rt
