#include "ingest/hesai_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ingest/bytes.hpp"

namespace rt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kFull = SpinScan::kFull;
int wrap(int a) noexcept { return SpinScan::wrap(a); }

HesaiDecoder::Layout layout_of(HesaiModel m) noexcept {
  HesaiDecoder::Layout l;
  // XT family tail: 10 reserved, return mode, u16 motor speed, UTC (6), u32 us, factory, u32 sequence.
  auto xt = [&](int lasers, int blocks) {
    l.body = 12;
    l.lasers = lasers;
    l.blocks = blocks;
    l.unit = 4;
    const std::size_t tail = 12 + static_cast<std::size_t>(blocks) * (2 + static_cast<std::size_t>(lasers) * 4);
    l.ret_mode = tail + 10;
    l.utc = tail + 13;
    l.stamp = tail + 19;
    l.size = tail + 28;
  };
  switch (m) {
    case HesaiModel::kPandar40P:
      // 10 x (FF EE, azimuth, 40 x 3 B), tail: 5 reserved, temp, 2 reserved, motor, u32 us, return, factory, UTC.
      l = {.size = 1262,
           .body = 0,
           .lasers = 40,
           .blocks = 10,
           .unit = 3,
           .block_flag = true,
           .ret_mode = 1254,
           .utc = 1256,
           .stamp = 1250,
           .year_base = 2000};
      break;
    case HesaiModel::kPandar64:
      // 8 B header, 6 x (azimuth, 64 x 3 B), tail as the 40P's plus a u32 sequence.
      l = {.size = 1198,
           .body = 8,
           .lasers = 64,
           .blocks = 6,
           .unit = 3,
           .block_flag = false,
           .ret_mode = 1186,
           .utc = 1188,
           .stamp = 1182,
           .year_base = 1900};
      break;
    case HesaiModel::kPandarQT64:
      // 12 B pre-header + header, 4 x (azimuth, 64 x 4 B), tail: 10 reserved, motor, u32 us, return, factory, UTC, sequence.
      l = {.size = 1072,
           .body = 12,
           .lasers = 64,
           .blocks = 4,
           .unit = 4,
           .block_flag = false,
           .ret_mode = 1060,
           .utc = 1062,
           .stamp = 1056,
           .year_base = 1900};
      break;
    case HesaiModel::kPandarQT128:
      // 12 B pre-header + header, 2 x (azimuth, 128 x 4 B), u32 CRC, 17 B functional safety, then
      // the tail: 5 reserved, mode flag, 6 reserved, return mode (offset 1073), motor speed, UTC, ...
      // Only the return mode is read (frames use host time).
      l = {.size = 1127,
           .body = 12,
           .lasers = 128,
           .blocks = 2,
           .unit = 4,
           .block_flag = false,
           .ret_mode = 1073,
           .utc = 0,
           .stamp = 0,
           .year_base = 1900};
      break;
    case HesaiModel::kPandarXT16: xt(16, 8); break;
    case HesaiModel::kPandarXT32: xt(32, 8); break;
    case HesaiModel::kPandarXT32M: xt(32, 6); break;
  }
  return l;
}

// UTC date-time (6 B: year since year_base, month, day, hour, minute, second) + us -> ns; 0 if invalid.
std::int64_t hesai_time_ns(const std::uint8_t* utc, std::uint32_t us, int year_base) noexcept {
  const int year = year_base + utc[0];
  if (utc[1] < 1 || utc[1] > 12 || utc[2] < 1 || utc[2] > 31 || utc[3] > 23 || utc[4] > 59 || utc[5] > 60 || us >= 1000000U) {
    return 0;
  }
  std::tm tm{};
  tm.tm_year = year - 1900;
  tm.tm_mon = utc[1] - 1;
  tm.tm_mday = utc[2];
  tm.tm_hour = utc[3];
  tm.tm_min = utc[4];
  tm.tm_sec = utc[5];
  const std::time_t t = timegm(&tm);
  if (t < 0) return 0;
  return static_cast<std::int64_t>(t) * 1000000000LL + static_cast<std::int64_t>(us) * 1000LL;
}

}  // namespace

HesaiModel hesai_model_from(const std::string& name) {
  std::string n;
  for (char c : name)
    if (c != '-' && c != '_' && c != ' ') n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (n.rfind("pandar", 0) == 0) n = n.substr(6);
  if (n == "40p" || n == "40") return HesaiModel::kPandar40P;
  if (n == "64") return HesaiModel::kPandar64;
  if (n == "qt64" || n == "qt") return HesaiModel::kPandarQT64;
  if (n == "qt128") return HesaiModel::kPandarQT128;
  if (n == "xt16") return HesaiModel::kPandarXT16;
  if (n == "xt32") return HesaiModel::kPandarXT32;
  if (n == "xt32m" || n == "xt32m2x") return HesaiModel::kPandarXT32M;
  throw std::runtime_error("Hesai model '" + name +
                           "' not supported (Pandar40P, Pandar64, PandarQT64, PandarQT128, PandarXT16, PandarXT32, PandarXT32M)");
}

const char* hesai_model_name(HesaiModel m) noexcept {
  switch (m) {
    case HesaiModel::kPandar40P: return "Pandar40P";
    case HesaiModel::kPandar64: return "Pandar64";
    case HesaiModel::kPandarQT64: return "PandarQT64";
    case HesaiModel::kPandarQT128: return "PandarQT128";
    case HesaiModel::kPandarXT16: return "PandarXT16";
    case HesaiModel::kPandarXT32: return "PandarXT32";
    case HesaiModel::kPandarXT32M: return "PandarXT32M";
  }
  return "?";
}

std::size_t hesai_packet_bytes(HesaiModel m) noexcept { return layout_of(m).size; }

HesaiCalibration parse_hesai_calibration(const std::string& text, const std::string& origin) {
  HesaiCalibration cal;
  cal.origin = origin;
  std::istringstream in(text);
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!std::isdigit(static_cast<unsigned char>(line[0]))) continue;  // the header line
    std::istringstream ls(line);
    std::string id, el, az;
    if (!std::getline(ls, id, ',') || !std::getline(ls, el, ',') || !std::getline(ls, az, ',')) {
      throw std::runtime_error("Hesai calibration " + origin + ": line " + std::to_string(row) +
                               " is not 'channel,elevation,azimuth'");
    }
    char* end = nullptr;
    const long ch = std::strtol(id.c_str(), &end, 10);
    const double e = std::strtod(el.c_str(), nullptr), a = std::strtod(az.c_str(), nullptr);
    if (ch != static_cast<long>(cal.elevation_deg.size()) + 1) {
      throw std::runtime_error("Hesai calibration " + origin + ": line " + std::to_string(row) + ": channel " + id +
                               " out of order (expected " + std::to_string(cal.elevation_deg.size() + 1) + ")");
    }
    if (!(std::abs(e) <= 90.0) || !(std::abs(a) <= 180.0)) {
      throw std::runtime_error("Hesai calibration " + origin + ": line " + std::to_string(row) + ": angle out of range");
    }
    cal.elevation_deg.push_back(e);
    cal.azimuth_deg.push_back(a);
  }
  if (cal.elevation_deg.empty()) throw std::runtime_error("Hesai calibration " + origin + ": no channel rows");
  return cal;
}

HesaiCalibration load_hesai_calibration(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("Hesai calibration " + path + ": cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_hesai_calibration(ss.str(), path);
}

HesaiDecoder::HesaiDecoder(HesaiModel model, HesaiCalibration calibration, SpinOptions options)
    : model_(model), cal_(std::move(calibration)), opt_(options), lay_(layout_of(model)), spin_(options) {
  if (static_cast<int>(cal_.elevation_deg.size()) != lay_.lasers) {
    throw std::runtime_error("Hesai calibration " + cal_.origin + ": holds " + std::to_string(cal_.elevation_deg.size()) +
                             " channels, the " + hesai_model_name(model_) + " has " + std::to_string(lay_.lasers));
  }
  for (std::size_t i = 0; i < cal_.elevation_deg.size(); ++i) {
    cos_el_.push_back(static_cast<float>(std::cos(cal_.elevation_deg[i] * kPi / 180.0)));
    sin_el_.push_back(static_cast<float>(std::sin(cal_.elevation_deg[i] * kPi / 180.0)));
    az_off_.push_back(static_cast<int>(std::lround(cal_.azimuth_deg[i] * 100.0)));
  }
  // Up to ~1000 blocks per revolution at 0.2 deg... bounded by 3600 blocks x lasers x 3 returns.
  max_points_ = static_cast<std::size_t>(lay_.lasers) * 3600U * 2U;
  // Frames are cut per channel (spin_scan.hpp): the points that wait for the
  // next frame span the calibration's azimuth offsets (plus a block).
  const auto [lo, hi] = std::minmax_element(az_off_.begin(), az_off_.end());
  spin_.set_channel_offsets(*lo, *hi);
  const auto span = static_cast<std::size_t>(spin_.channel_offset_span()) + 100U;
  acc_.set_capacity(max_points_, std::min(max_points_, max_points_ * span / static_cast<std::size_t>(kFull) +
                                                           2U * static_cast<std::size_t>(lay_.lasers) * 16U));
}

void HesaiDecoder::restart(const SpinOptions& options) noexcept {
  opt_ = options;
  spin_.restart(options);
  acc_.reset();
  last_az0_ = -1;
  last_stamp_ = 0;
  ignored_ = 0;
  next_frame_id_ = 0;
  frame_t0_ns_ = next_t0_ns_ = 0;
}

std::string HesaiDecoder::describe() const {
  return std::string("Hesai ") + hesai_model_name(model_) + " (" + cal_.origin + "), cut at " +
         std::to_string(opt_.cut_azimuth_deg) + " deg";
}

void HesaiDecoder::finish_frame() noexcept {
  if (!acc_.active()) return;
  acc_.finish(spin_.completeness());
}

// The current frame ends; the one begun near the cut becomes current.
void HesaiDecoder::promote_frame() noexcept {
  acc_.promote(spin_.completeness());
  spin_.promote_bins();
  frame_t0_ns_ = next_t0_ns_;
}

void HesaiDecoder::flush() noexcept { finish_frame(); }

std::optional<RefusalReason> HesaiDecoder::feed(const std::uint8_t* d, std::size_t size, std::int64_t host_ns) noexcept {
  if (d == nullptr || size < lay_.size) return RefusalReason::kTooShort;
  // The Pandar40P may append a 4 B UDP sequence number.
  if (size != lay_.size && !(model_ == HesaiModel::kPandar40P && size == lay_.size + 4)) return RefusalReason::kWrongSize;
  float unit = lay_.dist_unit_m;
  if (model_ == HesaiModel::kPandar40P) {
    if (d[0] != 0xFF || d[1] != 0xEE) return RefusalReason::kBadHeader;
  } else if (model_ == HesaiModel::kPandar64) {
    if (d[0] != 0xEE || d[1] != 0xFF) return RefusalReason::kBadHeader;
    if (d[2] != lay_.lasers || d[3] != lay_.blocks) return RefusalReason::kForeign;
    if (d[5] != 0) unit = static_cast<float>(d[5]) * 1e-3F;
  } else {
    if (d[0] != 0xEE || d[1] != 0xFF) return RefusalReason::kBadHeader;
    if (d[6] != lay_.lasers || d[7] != lay_.blocks) return RefusalReason::kForeign;
    if (d[9] != 0) unit = static_cast<float>(d[9]) * 1e-3F;
  }
  const std::size_t flag = lay_.block_flag ? 2 : 0;
  const std::size_t block_bytes = flag + 2 + static_cast<std::size_t>(lay_.lasers) * lay_.unit;
  int az[16] = {};
  for (int b = 0; b < lay_.blocks; ++b) {
    const std::uint8_t* blk = d + lay_.body + static_cast<std::size_t>(b) * block_bytes;
    if (lay_.block_flag && (blk[0] != 0xFF || blk[1] != 0xEE)) return RefusalReason::kBadHeader;
    az[b] = bytes::u16(blk + flag);
    if (az[b] >= kFull) return RefusalReason::kBadField;
  }
  std::int64_t sensor_ns = 0;
  if (lay_.utc != 0) sensor_ns = hesai_time_ns(d + lay_.utc, bytes::u32(d + lay_.stamp), lay_.year_base);

  // A duplicated packet (same first azimuth and sensor stamp as the previous) adds nothing.
  const std::uint32_t stamp_word = lay_.stamp != 0 ? bytes::u32(d + lay_.stamp) : 0;
  if (az[0] == last_az0_ && stamp_word == last_stamp_ && (lay_.stamp != 0 || sensor_ns != 0)) {
    ++ignored_;
    return std::nullopt;
  }
  last_az0_ = az[0];
  last_stamp_ = stamp_word;
  spin_.packet(az[0], host_ns);
  const std::int64_t now_ns = plausible_epoch_ns(sensor_ns) ? sensor_ns : host_ns;  // as FrameAccumulator stamps
  // Dual return: blocks come in pairs of one firing; a channel that saw one
  // echo repeats it in both blocks, one point, kept from the first block.
  const bool dual = lay_.ret_mode != 0 && (d[lay_.ret_mode] == 0x39 || d[lay_.ret_mode] == 0x3B || d[lay_.ret_mode] == 0x3C);

  for (int b = 0; b < lay_.blocks; ++b) {
    const SpinScan::Step step = spin_.advance(az[b]);
    if (step.finish_pending) {
      promote_frame();
      spin_.frame_cut_short();
    }
    if (step.begin) {
      acc_.begin_next(next_frame_id_++, sensor_ns, host_ns);
      next_t0_ns_ = plausible_epoch_ns(sensor_ns) ? sensor_ns : host_ns;
    }
    if (step.finish) {
      promote_frame();
      spin_.frame_end(host_ns);
    }
    const std::uint8_t* blk = d + lay_.body + static_cast<std::size_t>(b) * block_bytes + flag + 2;
    const std::uint8_t* twin = (dual && (b % 2) == 1 && az[b - 1] == az[b]) ? blk - block_bytes : nullptr;
    const auto t_cur = static_cast<std::uint32_t>(std::clamp<std::int64_t>(now_ns - frame_t0_ns_, 0, 0xFFFFFFFFLL));
    const auto t_next = static_cast<std::uint32_t>(std::clamp<std::int64_t>(now_ns - next_t0_ns_, 0, 0xFFFFFFFFLL));
    for (int ch = 0; ch < lay_.lasers; ++ch) {
      const std::uint8_t* u = blk + static_cast<std::size_t>(ch) * lay_.unit;
      const int a = wrap(az[b] + az_off_[static_cast<std::size_t>(ch)]);
      const bool next = spin_.in_next(a);
      spin_.mark(a, next);
      const std::uint16_t raw = bytes::u16(u);
      if (raw == 0) continue;
      if (twin != nullptr && bytes::u16(twin + static_cast<std::size_t>(ch) * lay_.unit) == raw) continue;
      const float r = static_cast<float>(raw) * unit;
      if (!spin_.in_range(r) || !spin_.in_fov(a)) continue;
      const float xy = r * cos_el_[static_cast<std::size_t>(ch)];
      const float x = xy * spin_.cos(a), y = -xy * spin_.sin(a), z = r * sin_el_[static_cast<std::size_t>(ch)];
      if (next) {
        acc_.add_next(x, y, z, static_cast<float>(u[2]), static_cast<std::uint16_t>(ch), t_next);
      } else {
        acc_.add(x, y, z, static_cast<float>(u[2]), static_cast<std::uint16_t>(ch), t_cur);
      }
    }
  }
  acc_.touch(host_ns);
  return std::nullopt;
}

}  // namespace rt
