#include "ingest/velodyne_decoder.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#if RT_VELODYNE_AVX2
#include <immintrin.h>
#endif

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

// The user manuals' timing tables.
double velodyne_slot_time_us(VelodyneModel m, int slot) noexcept {
  switch (m) {
    case VelodyneModel::kVLP16:
      // 16 lasers every 2.304 us, a sequence every 55.296 us, two sequences per block.
      return (slot / 16) * 55.296 + (slot % 16) * 2.304;
    case VelodyneModel::kVLP32C:
      // VLP-32C manual: the 32 lasers fire in 16 pairs (packet channels 2k and
      // 2k+1 together), a pair every 2.304 us, then 18.432 us of recharge: a
      // firing sequence of 16 x 2.304 + 18.432 = 55.296 us, one per block.
      return (slot / 2) * 2.304;
    case VelodyneModel::kHDL32E:
      // One laser every 1.152 us; a sequence takes 46.080 us.
      return slot * 1.152;
    case VelodyneModel::kVLS128: {
      // 8 lasers per firing group, a group every 2.665 us; groups 8..15 (banks
      // 2 and 3) follow a one-group maintenance gap.
      const int g = slot / 8;
      return (g + g / 8) * 2.665;
    }
  }
  return 0.0;
}

double velodyne_block_period_us(VelodyneModel m) noexcept {
  switch (m) {
    case VelodyneModel::kVLP16: return 110.592;
    case VelodyneModel::kVLP32C: return 55.296;
    case VelodyneModel::kHDL32E: return 46.08;
    case VelodyneModel::kVLS128: return 53.3;
  }
  return 0.0;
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
  if (!root.IsMap() || !root["lasers"] || !root["lasers"].IsSequence())
    fail(origin, "no 'lasers' list (is this a velodyne_pointcloud calibration?)");
  try {
    const auto lasers = root["lasers"];
    int n = static_cast<int>(lasers.size());
    if (root["num_lasers"]) n = root["num_lasers"].as<int>();
    if (n < 1 || n > 128 || static_cast<std::size_t>(n) != lasers.size()) {
      fail(origin,
           "num_lasers " + std::to_string(n) + " does not match the " + std::to_string(lasers.size()) + " entries of 'lasers'");
    }
    cal.lasers.resize(static_cast<std::size_t>(n));
    std::vector<bool> seen(static_cast<std::size_t>(n), false);
    for (const auto& l : lasers) {
      if (!l["laser_id"] || !l["vert_correction"]) fail(origin, "a laser entry lacks laser_id or vert_correction");
      const int id = l["laser_id"].as<int>();
      if (id < 0 || id >= n || seen[static_cast<std::size_t>(id)])
        fail(origin, "laser_id " + std::to_string(id) + " out of range or repeated");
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

bool VelodyneDecoder::avx2_supported() noexcept {
#if RT_VELODYNE_AVX2
  return __builtin_cpu_supports("avx2") != 0 && __builtin_cpu_supports("popcnt") != 0;
#else
  return false;
#endif
}

VelodyneDecoder::VelodyneDecoder(VelodyneModel model, VelodyneCalibration calibration, SpinOptions options)
    : model_(model), cal_(std::move(calibration)), opt_(options), spin_(options) {
  lasers_ = velodyne_lasers(model_);
  if (static_cast<int>(cal_.lasers.size()) != lasers_) {
    fail(cal_.origin, "holds " + std::to_string(cal_.lasers.size()) + " lasers, the " + velodyne_model_name(model_) + " has " +
                          std::to_string(lasers_));
  }
  // Distance unit: VLP-16 / HDL-32E 2 mm, VLP-32C and VLS-128 4 mm (manuals). The
  // shipped VLS128.yaml says 0.007, which no firmware uses, so the model decides.
  resolution_ = (model_ == VelodyneModel::kVLS128 || model_ == VelodyneModel::kVLP32C) ? 0.004F : 0.002F;
  for (const auto& l : cal_.lasers) {
    LaserTable t{static_cast<float>(std::cos(l.rot_correction)),
                 static_cast<float>(std::sin(l.rot_correction)),
                 static_cast<float>(std::cos(l.vert_correction)),
                 static_cast<float>(std::sin(l.vert_correction)),
                 static_cast<float>(l.dist_correction),
                 static_cast<float>(l.vert_offset),
                 static_cast<float>(l.horiz_offset),
                 static_cast<float>(l.rot_correction * 18000.0 / kPi),
                 0.0F,
                 0.0F};
    t.vert_sin = t.vert_off * t.sin_vert;
    t.vert_cos = t.vert_off * t.cos_vert;
    lt_.push_back(t);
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
  ros_block_az_ = opt_.ros_compatible_azimuth && (model_ == VelodyneModel::kVLP32C || model_ == VelodyneModel::kHDL32E);
  // Firing time of each slot after its block [us], and as a share of a firing sequence.
  sequence_us_ = velodyne_block_period_us(model_);
  for (int k = 0; k < 128; ++k) {
    const double slot = velodyne_slot_time_us(model_, model_ == VelodyneModel::kVLS128 ? k : k % 32);
    slot_us_[static_cast<std::size_t>(k)] = static_cast<float>(slot);
    slot_frac_[static_cast<std::size_t>(k)] = static_cast<float>(slot / sequence_us_);
  }
  // Firing time of each slot after the packet stamp, by the block's firing sequence [us, truncated].
  for (std::size_t q = 0; q < static_cast<std::size_t>(kBlocks); ++q) {
    for (std::size_t k = 0; k < 128; ++k) {
      fire_off_[q * 128 + k] = static_cast<std::int32_t>(static_cast<double>(q) * sequence_us_ + static_cast<double>(slot_us_[k]));
    }
  }
  fire_off_max_ = *std::max_element(fire_off_.begin(), fire_off_.end());
  for (std::size_t k = 0; k < fire_off_.size(); ++k) fire_off_ns_[k] = static_cast<std::uint32_t>(fire_off_[k]) * 1000U;
  avx2_ = avx2_supported();
  // The laser tables by slot index, for loops over a block's slots: VLP-16
  // blocks hold two 16-laser sequences, the others one laser per slot (bank * 32 + j).
  for (std::size_t k = 0; k < 128; ++k) {
    const std::size_t laser = k % lt_.size();
    const LaserTable& L = lt_[laser];
    st_.ring[k] = static_cast<std::uint16_t>(laser);
    st_.rot_units[k] = L.rot_units;
    st_.dist_corr[k] = L.dist_corr;
    st_.cos_rot[k] = L.cos_rot;
    st_.sin_rot[k] = L.sin_rot;
    st_.cos_vert[k] = L.cos_vert;
    st_.sin_vert[k] = L.sin_vert;
    st_.vert_sin[k] = L.vert_sin;
    st_.vert_cos[k] = L.vert_cos;
    st_.horiz_off[k] = L.horiz_off;
  }
}

void VelodyneDecoder::restart(const SpinOptions& options) noexcept {
  opt_ = options;
  ros_rot_ = opt_.ros_compatible_azimuth && model_ == VelodyneModel::kVLS128;
  ros_block_az_ = opt_.ros_compatible_azimuth && (model_ == VelodyneModel::kVLP32C || model_ == VelodyneModel::kHDL32E);
  spin_.restart(options);
  acc_.reset();
  last_az0_ = -1;
  last_ts_us_ = 0;
  ignored_ = 0;
  next_frame_id_ = 0;
  last_diff_ = 0;
  frame_t0_us_ = next_t0_us_ = 0;
  last_fire_az_ = -1;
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

// Point time after the frame's first point [ns]; the hour may roll over inside the frame.
std::uint32_t VelodyneDecoder::offset_ns(std::int64_t fire, std::int64_t t0) noexcept {
  std::int64_t t = fire - t0;
  if (t < 0) t += 3600LL * 1000000LL;
  return static_cast<std::uint32_t>(std::min<std::int64_t>(t * 1000, 0xFFFFFFFFLL));
}

// Everything of a block's 32 slots that does not depend on the frame they go
// to: plain loops over arrays, which the compiler vectorises (no branch, no
// table lookup in the arithmetic ones). Compiled twice on x86-64: for the
// baseline (SSE2) and for AVX2, chosen at run time (the same IEEE operations
// lane by lane, no contraction: the same results bit for bit).
#if RT_VELODYNE_AVX2
namespace {
// A block's 32 slots of 3 bytes into int32 distances (and reflectivities when
// `refl`), 8 at a time: two 12-byte groups of 4 slots, spread by a byte
// shuffle. The last load reads 4 bytes past the block's data: the next
// block's flag, or the packet's stamp after the last block.
__attribute__((target("avx2"))) void unpack_slots_avx2(const std::uint8_t* data, std::int32_t* raw, std::int32_t* refl) noexcept {
  constexpr char Z = -128;                                                                  // a zero byte
  const __m256i to_raw = _mm256_setr_epi8(0, 1, Z, Z, 3, 4, Z, Z, 6, 7, Z, Z, 9, 10, Z, Z,  //
                                          0, 1, Z, Z, 3, 4, Z, Z, 6, 7, Z, Z, 9, 10, Z, Z);
  const __m256i to_refl = _mm256_setr_epi8(2, Z, Z, Z, 5, Z, Z, Z, 8, Z, Z, Z, 11, Z, Z, Z,  //
                                           2, Z, Z, Z, 5, Z, Z, Z, 8, Z, Z, Z, 11, Z, Z, Z);
  for (int g = 0; g < 32; g += 8) {
    const std::uint8_t* p = data + static_cast<std::size_t>(g) * 3;
    const __m256i v = _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))),
                                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 12)), 1);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(raw + g), _mm256_shuffle_epi8(v, to_raw));
    if (refl != nullptr) _mm256_storeu_si256(reinterpret_cast<__m256i*>(refl + g), _mm256_shuffle_epi8(v, to_refl));
  }
}
}  // namespace
#endif

template <bool RosRot, bool Wide>
[[gnu::always_inline]] inline void VelodyneDecoder::decode_block_impl(const std::uint8_t* data, const std::uint8_t* twin,
                                                                      int slot0, int base, int diff, Slots& o) noexcept {
  constexpr int kSlots = 32;
  const float basef = static_cast<float>(base), difff = static_cast<float>(diff);
  const float res = resolution_;
  const SpinScan::Hot h = spin_.hot();
  const auto s0 = static_cast<std::size_t>(slot0);
  const float* frac = slot_frac_.data() + s0;
  const float* rot_units = st_.rot_units.data() + s0;
  const float* dist_corr = st_.dist_corr.data() + s0;
  const float* cos_rot = st_.cos_rot.data() + s0;
  const float* sin_rot = st_.sin_rot.data() + s0;
  const float* cos_vert = st_.cos_vert.data() + s0;
  const float* sin_vert = st_.sin_vert.data() + s0;
  const float* vert_sin = st_.vert_sin.data() + s0;
  const float* vert_cos = st_.vert_cos.data() + s0;
  const float* horiz_off = st_.horiz_off.data() + s0;
  // Each slot: u16 distance, u8 reflectivity.
  std::int32_t raw[kSlots], again[kSlots], refl[kSlots];
#if RT_VELODYNE_AVX2
  if constexpr (Wide) {
    unpack_slots_avx2(data, raw, refl);
    if (twin != nullptr) unpack_slots_avx2(twin, again, nullptr);
  } else
#endif
  {
    // One 32-bit load a slot (the block's last slot reads the next block's
    // first byte or the packet's stamp).
    for (int j = 0; j < kSlots; ++j) {
      std::uint32_t v;
      std::memcpy(&v, data + static_cast<std::size_t>(j) * 3, 4);
      raw[j] = static_cast<std::int32_t>(v & 0xFFFFU);
      refl[j] = static_cast<std::int32_t>((v >> 16) & 0xFFU);
    }
    if (twin != nullptr) {
      for (int j = 0; j < kSlots; ++j) again[j] = bytes::u16(twin + static_cast<std::size_t>(j) * 3);
    }
  }
  if (twin == nullptr) {
    for (int j = 0; j < kSlots; ++j) again[j] = -1;  // never a distance
  }
  // The firing azimuth of each slot, interpolated by its firing time (the
  // lasers of a firing group share it; base + shift lies in [0, 36500)), and
  // the corrected azimuth, rounded half up to 0.01 deg (as lround: the sum
  // lies in [-18000, 54500)): it decides the frame of the point (cut per
  // channel, spin_scan.hpp); nebula's VLS-128 decoder also computes the point
  // from it and filters the field of view by it.
  for (int j = 0; j < kSlots; ++j) {
    const float shift = difff * frac[j];
    o.fire_az[j] = SpinScan::wrap_near(base + static_cast<int>(shift + 0.5F));
    o.ac[j] = SpinScan::wrap_near(SpinScan::round_half_up(basef + shift - rot_units[j]));
    o.bin[j] = h.bin(o.ac[j]);
  }
  // cos/sin of the angle the point is computed at, and the field of view there.
  float c[kSlots], sn[kSlots];
  std::int32_t fov[kSlots];
  const int* at = RosRot ? o.ac : o.fire_az;
  for (int g = 0; g < kSlots; g += 8) {
    if (!RosRot && at[g] == at[g + 7]) {
      // Eight slots of one firing group (VLS-128: the azimuths rise with j, so all equal).
      const SpinScan::CosSin t = h.trig[at[g]];
      const std::int32_t in = SpinScan::fov_test(at[g], h.fov_lo, h.fov_len, h.fov_out);
      for (int j = g; j < g + 8; ++j) {
        c[j] = t.c;
        sn[j] = t.s;
        fov[j] = in;
      }
      continue;
    }
    for (int j = g; j < g + 8; ++j) {
      const SpinScan::CosSin t = h.trig[at[j]];
      c[j] = t.c;
      sn[j] = t.s;
      fov[j] = SpinScan::fov_test(at[j], h.fov_lo, h.fov_len, h.fov_out);
    }
  }
  const float min_r = h.min_r, max_r = h.max_r;
  // Results into locals first: stores through `o` could alias the tables.
  std::int32_t keep[kSlots];
  float x[kSlots], y[kSlots], z[kSlots], intensity[kSlots];
  for (int j = 0; j < kSlots; ++j) {
    intensity[j] = static_cast<float>(refl[j]);
    const float r = static_cast<float>(raw[j]) * res + dist_corr[j];
    keep[j] = (raw[j] != 0 ? 1 : 0) & (again[j] != raw[j] ? 1 : 0) & (r >= min_r ? 1 : 0) & (r <= max_r ? 1 : 0) & fov[j];
    float cr, sr;
    if constexpr (RosRot) {
      cr = c[j];
      sr = sn[j];
    } else {
      // cos/sin(a - rot) by the angle-difference identities on the tables.
      cr = c[j] * cos_rot[j] + sn[j] * sin_rot[j];
      sr = sn[j] * cos_rot[j] - c[j] * sin_rot[j];
    }
    const float xy = r * cos_vert[j] - vert_sin[j];
    x[j] = xy * cr + horiz_off[j] * sr;
    y[j] = -(xy * sr - horiz_off[j] * cr);
    z[j] = r * sin_vert[j] + vert_cos[j];
  }
  std::memcpy(o.keep, keep, sizeof keep);
  std::memcpy(o.x, x, sizeof x);
  std::memcpy(o.y, y, sizeof y);
  std::memcpy(o.z, z, sizeof z);
  std::memcpy(o.intensity, intensity, sizeof intensity);
}

template <bool RosRot>
void VelodyneDecoder::decode_block(const std::uint8_t* data, const std::uint8_t* twin, int slot0, int base, int diff,
                                   Slots& o) noexcept {
#if RT_VELODYNE_AVX2
  if (avx2_) {
    decode_block_avx2<RosRot>(data, twin, slot0, base, diff, o);
    return;
  }
#endif
  decode_block_impl<RosRot, false>(data, twin, slot0, base, diff, o);
}

#if RT_VELODYNE_AVX2
template <bool RosRot>
__attribute__((target("avx2"))) void VelodyneDecoder::decode_block_avx2(const std::uint8_t* data, const std::uint8_t* twin,
                                                                        int slot0, int base, int diff, Slots& o) noexcept {
  decode_block_impl<RosRot, true>(data, twin, slot0, base, diff, o);
}
#endif

// Slots [j0, j1) of a block, all in the current frame: completeness marks,
// and every slot written at the next index of the writer's columns, only a
// kept return advancing it (no branch per slot).
void VelodyneDecoder::write_run(const Slots& o, int slot0, std::int64_t fire0_us, const std::int32_t* fire_off, int j0, int j1,
                                FrameAccumulator::Writer& w) noexcept {
  std::uint8_t* bins = spin_.hot().bins;
  const auto s0 = static_cast<std::size_t>(slot0);
  const std::uint16_t* ring = st_.ring.data() + s0;
  const std::int32_t* off = fire_off + s0;
  float *wx = w.x, *wy = w.y, *wz = w.z, *wi = w.intensity;
  std::uint16_t* wr = w.ring;
  std::uint32_t* wt = w.t_ns;
  std::size_t n = w.n;
  // Point times (stamp - frame start + slot offset) [us] * 1000 in 32-bit
  // arithmetic when every slot's lies in [0, 4.29 s] (the slot offsets rise
  // with j); otherwise offset_ns() for each.
  const std::int64_t tb = fire0_us - frame_t0_us_;
  const bool plain = tb + off[j0] >= 0 && (tb + off[j1 - 1]) * 1000 <= 0xFFFFFFFFLL;
  const auto tb_ns = static_cast<std::uint32_t>(static_cast<std::uint64_t>(tb * 1000));  // modulo 2^32
  for (int j = j0; j < j1; ++j) {
    bins[o.bin[j]] = 1;
    wx[n] = o.x[j];
    wy[n] = o.y[j];
    wz[n] = o.z[j];
    wi[n] = o.intensity[j];
    wr[n] = ring[j];
    wt[n] = tb_ns + static_cast<std::uint32_t>(off[j]) * 1000U;
    n += static_cast<std::size_t>(o.keep[j]);
  }
  if (!plain) {
    for (int j = j0, i = 0; j < j1; ++j) {
      if (o.keep[j] != 0) wt[w.n + static_cast<std::size_t>(i++)] = offset_ns(fire0_us + off[j], frame_t0_us_);
    }
  }
  w.n = n;
}

#if RT_VELODYNE_AVX2
namespace {
// Left-packing 8 lanes by a mask of kept lanes (AVX2 has no compress): per
// mask, the kept lanes' indices in order, 3 bits each, and the byte shuffle
// doing the same for 8 16-bit lanes.
struct PackTables {
  std::uint32_t lanes[256];
  alignas(16) std::uint8_t bytes16[256][16];
  PackTables() noexcept {
    for (int m = 0; m < 256; ++m) {
      std::uint32_t packed = 0;
      int k = 0;
      for (int i = 0; i < 8; ++i) {
        if ((m >> i) & 1) {
          packed |= static_cast<std::uint32_t>(i) << (3 * k);
          bytes16[m][2 * k] = static_cast<std::uint8_t>(2 * i);
          bytes16[m][2 * k + 1] = static_cast<std::uint8_t>(2 * i + 1);
          ++k;
        }
      }
      for (; k < 8; ++k) bytes16[m][2 * k] = bytes16[m][2 * k + 1] = 0x80;  // zero
      lanes[m] = packed;
    }
  }
};
const PackTables kPack;
constexpr std::array<std::uint32_t, 32> kNoOffsets{};  // saturated point times: the same for every slot
}  // namespace

// write_run() for a whole block with its point times in 32-bit arithmetic:
// 8 slots at a time, the kept ones packed to the front of each column with
// one permutation (the same points at the same indices as write_run).
__attribute__((target("avx2,popcnt"))) void VelodyneDecoder::write_block_avx2(const Slots& o, int slot0, std::uint32_t tb_ns,
                                                                              const std::uint32_t* off_ns,
                                                                              FrameAccumulator::Writer& w) noexcept {
  std::uint8_t* bins = spin_.hot().bins;
  for (int j = 0; j < 32; ++j) bins[o.bin[j]] = 1;
  const std::uint16_t* ring = st_.ring.data() + slot0;
  std::size_t n = w.n;
  const __m256i shifts = _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21);
  const __m256i seven = _mm256_set1_epi32(7);
  const __m256i tb = _mm256_set1_epi32(static_cast<int>(tb_ns));
  for (int g = 0; g < 32; g += 8) {
    const __m256i keep = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(o.keep + g));
    const int m = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(keep, _mm256_setzero_si256())));
    const __m256i idx = _mm256_and_si256(_mm256_srlv_epi32(_mm256_set1_epi32(static_cast<int>(kPack.lanes[m])), shifts), seven);
    _mm256_storeu_ps(w.x + n, _mm256_permutevar8x32_ps(_mm256_loadu_ps(o.x + g), idx));
    _mm256_storeu_ps(w.y + n, _mm256_permutevar8x32_ps(_mm256_loadu_ps(o.y + g), idx));
    _mm256_storeu_ps(w.z + n, _mm256_permutevar8x32_ps(_mm256_loadu_ps(o.z + g), idx));
    _mm256_storeu_ps(w.intensity + n, _mm256_permutevar8x32_ps(_mm256_loadu_ps(o.intensity + g), idx));
    const __m256i t = _mm256_add_epi32(tb, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(off_ns + g)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(w.t_ns + n), _mm256_permutevar8x32_epi32(t, idx));
    const __m128i r = _mm_loadu_si128(reinterpret_cast<const __m128i*>(ring + g));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(w.ring + n),
                     _mm_shuffle_epi8(r, _mm_load_si128(reinterpret_cast<const __m128i*>(kPack.bytes16[m]))));
    n += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(m)));
  }
  w.n = n;
}
#endif

// The same near the cut (a frame has begun: each point goes by its corrected
// azimuth) or near the frame's bound: checked appends.
void VelodyneDecoder::write_checked(const Slots& o, int slot0, std::int64_t fire0_us, const std::int32_t* fire_off, int j0,
                                    int j1) noexcept {
  for (int j = j0; j < j1; ++j) {
    const auto s = static_cast<std::size_t>(slot0 + j);
    const bool next = spin_.in_next(o.ac[j]);
    spin_.mark_bin(o.bin[j], next);
    if (o.keep[j] == 0) continue;
    const std::uint32_t t_ns = offset_ns(fire0_us + fire_off[s], next ? next_t0_us_ : frame_t0_us_);
    if (next) {
      acc_.add_next(o.x[j], o.y[j], o.z[j], o.intensity[j], st_.ring[s], t_ns);
    } else {
      acc_.add(o.x[j], o.y[j], o.z[j], o.intensity[j], st_.ring[s], t_ns);
    }
  }
}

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

  spin_.packet(az[0], host_ns);

  // Azimuth of each block and the step used to interpolate its firings. By
  // the manual: the block's own azimuth and the step to the next firing
  // sequence (the next block with another azimuth). In the ROS/nebula-
  // compatible mode, as those drivers compute it (their clouds are the
  // references): single return, the step to the raw next block and none for
  // the last block; dual return, even blocks interpolate to the next pair,
  // odd blocks take the next pair's azimuth with no interpolation, and the
  // last pair gets none; VLP-32C and HDL-32E, none at all (every laser at
  // its block's azimuth).
  const bool dual = d[1204] == 0x39;
  int ros_last = 0;
  int seq = 0;  // firing sequences before block b (blocks with another azimuth than the one before)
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
      if (diff > 500 || ros_block_az_) diff = 0;  // a gap or restart inside the packet; or no interpolation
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
    if (b > 0 && az[b] != az[b - 1]) ++seq;
    const std::uint8_t* blk = d + static_cast<std::size_t>(b) * kBlockBytes + 4;
    // Dual return: the blocks of a pair repeat each other when the sensor saw
    // one echo only; the repeat is one point, kept from the first block.
    const std::uint8_t* twin = (dual && (b % 2) == 1 && az[b - 1] == az[b]) ? blk - kBlockBytes : nullptr;
    const int slot0 = model_ == VelodyneModel::kVLP16 ? 0 : bank[b] * 32;
    const std::int32_t* fire_off = fire_off_.data() + static_cast<std::size_t>(seq) * 128U;
    Slots o;
    if (ros_rot_) {
      decode_block<true>(blk, twin, slot0, base, diff, o);
    } else {
      decode_block<false>(blk, twin, slot0, base, diff, o);
    }
    FrameAccumulator::Writer w{};
    // Away from the cut (no frame begun, no firing of the block can cut: its
    // azimuths rise by at most 5 deg) the whole block goes to the current frame.
    if (!spin_.pending() && spin_.advance_quiet(o.fire_az[0], o.fire_az[0] + wrap(o.fire_az[31] - o.fire_az[0]))) {
      last_fire_az_ = o.fire_az[31];
      if (acc_.writer(32, w)) {
#if RT_VELODYNE_AVX2
        // The point times as offset_ns() computes them: (stamp - frame start +
        // slot offset) [us] * 1000 in 32-bit arithmetic (modulo 2^32) when all
        // lie in [0, 4.29 s]; all 0xFFFFFFFF when all saturate (before the
        // frame's start, i.e. an hour on, or 4.29 s after it).
        const std::int64_t tb = static_cast<std::int64_t>(ts_us) - frame_t0_us_;
        const std::int64_t first = tb + fire_off[slot0], last = tb + fire_off[slot0 + 31];
        const bool plain = first >= 0 && last * 1000 <= 0xFFFFFFFFLL;
        const bool saturated = (last < 0 && (first + 3600LL * 1000000LL) * 1000 > 0xFFFFFFFFLL) || first * 1000 > 0xFFFFFFFFLL;
        if (avx2_ && (plain || saturated)) {
          write_block_avx2(o, slot0, plain ? static_cast<std::uint32_t>(static_cast<std::uint64_t>(tb * 1000)) : 0xFFFFFFFFU,
                           plain ? fire_off_ns_.data() + (fire_off - fire_off_.data()) + slot0 : kNoOffsets.data(), w);
        } else {
          write_run(o, slot0, ts_us, fire_off, 0, 32, w);
        }
#else
        write_run(o, slot0, ts_us, fire_off, 0, 32, w);
#endif
        acc_.commit(w);
      } else {
        write_checked(o, slot0, ts_us, fire_off, 0, 32);
      }
      continue;
    }
    // Otherwise the frame cut is decided once per firing azimuth (a run of
    // slots). Slots that go to the current frame are written together, after
    // the cut decisions of the runs they span (which change no frame).
    bool open = false;
    int from = 0;  // with `open`: the first slot not written yet
    for (int j = 0; j < 32;) {
      const int a = o.fire_az[j];
      int end = j + 1;
      while (end < 32 && o.fire_az[end] == a) ++end;
      if (a != last_fire_az_) {  // a repeat cannot cut
        last_fire_az_ = a;
        const SpinScan::Step step = spin_.advance(a);
        if (step.finish_pending || step.begin || step.finish) {
          if (open) {
            write_run(o, slot0, ts_us, fire_off, from, j, w);
            acc_.commit(w);
            open = false;
          }
          if (step.finish_pending) {
            promote_frame();
            spin_.frame_cut_short();
          }
          if (step.begin) {
            acc_.begin_next(next_frame_id_++, 0, host_ns);
            next_t0_us_ = static_cast<std::int64_t>(ts_us) + fire_off[slot0 + j];
          }
          if (step.finish) {
            promote_frame();
            spin_.frame_end(host_ns);
          }
        }
      }
      if (!open && !spin_.pending()) {
        open = acc_.writer(static_cast<std::size_t>(32 - j), w);
        from = j;
      }
      if (!open) write_checked(o, slot0, ts_us, fire_off, j, end);
      j = end;
    }
    if (open) {
      write_run(o, slot0, ts_us, fire_off, from, 32, w);
      acc_.commit(w);
    }
  }
  acc_.touch(host_ns);
  return std::nullopt;
}

}  // namespace rt
