#include "ingest/ouster_decoder.hpp"

#include <algorithm>
#include <cmath>

#include "ingest/bytes.hpp"

namespace rt {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr std::uint32_t kLegacyValid = 0xFFFFFFFFU;  // legacy column status word: all bits set = valid
}  // namespace

OusterDecoder::OusterDecoder(OusterMetadata metadata, OusterDecodeOptions options) : md_(std::move(metadata)), opt_(options) {
  w_ = md_.columns_per_frame;
  h_ = md_.pixels_per_column;
  cpp_ = md_.columns_per_packet;
  const auto h = static_cast<std::size_t>(h_);
  switch (md_.profile) {
    case OusterProfile::kLegacy:
      px_bytes_ = 12;
      header_bytes_ = 0;
      col_bytes_ = 16 + h * 12 + 4;
      break;
    case OusterProfile::kRng19Rfl8Sig16Nir16:
      px_bytes_ = 12;
      header_bytes_ = 32;
      col_bytes_ = 12 + h * 12;
      break;
    case OusterProfile::kRng19Rfl8Sig16Nir16Dual:
      px_bytes_ = 16;
      header_bytes_ = 32;
      col_bytes_ = 12 + h * 16;
      break;
    case OusterProfile::kRng15Rfl8Nir8:
      px_bytes_ = 4;
      header_bytes_ = 32;
      col_bytes_ = 12 + h * 4;
      break;
  }
  packet_bytes_ = md_.packet_size();
  const int returns = (md_.returns() == 2 && opt_.second_return) ? 2 : 1;
  max_points_ = static_cast<std::size_t>(md_.window_columns()) * h * static_cast<std::size_t>(returns);

  cos_enc_.resize(static_cast<std::size_t>(w_));
  sin_enc_.resize(static_cast<std::size_t>(w_));
  for (int m = 0; m < w_; ++m) {
    const double te = 2.0 * kPi * (1.0 - static_cast<double>(m) / w_);
    cos_enc_[static_cast<std::size_t>(m)] = static_cast<float>(std::cos(te));
    sin_enc_[static_cast<std::size_t>(m)] = static_cast<float>(std::sin(te));
  }
  for (std::size_t i = 0; i < h; ++i) {
    const double ta = -2.0 * kPi * md_.beam_azimuth_deg[i] / 360.0;
    const double phi = 2.0 * kPi * md_.beam_altitude_deg[i] / 360.0;
    cos_az_.push_back(static_cast<float>(std::cos(ta)));
    sin_az_.push_back(static_cast<float>(std::sin(ta)));
    cos_alt_.push_back(static_cast<float>(std::cos(phi)));
    sin_alt_.push_back(static_cast<float>(std::sin(phi)));
  }
  bx_ = static_cast<float>(md_.beam_to_lidar[3]);
  bz_ = static_cast<float>(md_.beam_to_lidar[11]);
  n_ = std::sqrt(bx_ * bx_ + bz_ * bz_);
  const auto& T = md_.lidar_to_sensor;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) r_[r * 3 + c] = static_cast<float>(T[static_cast<std::size_t>(r * 4 + c)]);
    t_[r] = static_cast<float>(T[static_cast<std::size_t>(r * 4 + 3)]);
  }
  // Per beam: the direction in the sensor frame by the angle-sum identities,
  // folded with lidar -> sensor and mm -> m (the xyz() formula, rearranged).
  dir_.assign(9 * h, 0.0F);
  for (std::size_t i = 0; i < h; ++i) {
    const double ta = -2.0 * kPi * md_.beam_azimuth_deg[i] / 360.0;
    const double phi = 2.0 * kPi * md_.beam_altitude_deg[i] / 360.0;
    const double a = std::cos(phi) * std::cos(ta), b = std::cos(phi) * std::sin(ta), s = std::sin(phi);
    for (std::size_t r = 0; r < 3; ++r) {
      const double r0 = T[r * 4 + 0], r1 = T[r * 4 + 1], r2 = T[r * 4 + 2];
      dir_[(3 * r + 0) * h + i] = static_cast<float>(1e-3 * (r0 * a + r1 * b));
      dir_[(3 * r + 1) * h + i] = static_cast<float>(1e-3 * (r1 * a - r0 * b));
      dir_[(3 * r + 2) * h + i] = static_cast<float>(1e-3 * (r2 * s));
    }
  }
  dx_.assign(h, 0.0F);
  dy_.assign(h, 0.0F);
  dz_.assign(h, 0.0F);
  seen_.assign(static_cast<std::size_t>(w_), 0);
  acc_.set_capacity(max_points_);
  if (md_.frame_rate_hz > 0 && w_ > 0) column_ns_ = static_cast<std::int64_t>(1e9 / (md_.frame_rate_hz * w_));
}

std::int64_t OusterDecoder::frame_due_host_ns() const noexcept {
  if (last_mid_ < 0 || column_ns_ <= 0) return 0;
  // Columns from the last one taken to the window's last, and a whole
  // revolution more when the frame is already finished.
  const int win_end = (md_.column_window[0] + md_.window_columns() - 1) % w_;
  int to_go = (win_end - last_mid_ + w_) % w_;
  if (!acc_.active()) to_go += w_;
  return last_host_ns_ + column_ns_ / 10 * 9 * to_go;
}

std::string OusterDecoder::describe() const {
  return "Ouster " + (md_.prod_line.empty() ? std::string("sensor") : md_.prod_line) + " " + std::to_string(w_) + "x" +
         std::to_string(static_cast<int>(md_.frame_rate_hz)) + " " + std::to_string(h_) + " beams, " +
         ouster_profile_name(md_.profile) + ", column window [" + std::to_string(md_.column_window[0]) + ", " +
         std::to_string(md_.column_window[1]) + "]";
}

void OusterDecoder::xyz(int beam, int mid, double range_mm, float& x, float& y, float& z) const noexcept {
  const auto i = static_cast<std::size_t>(beam);
  const auto m = static_cast<std::size_t>(mid);
  const float d = static_cast<float>(range_mm) - n_;
  // cos/sin(theta_e + theta_a) by the angle-sum identities: no trig per point.
  const float ce = cos_enc_[m], se = sin_enc_[m];
  const float ct = ce * cos_az_[i] - se * sin_az_[i];
  const float st = se * cos_az_[i] + ce * sin_az_[i];
  const float xl = d * cos_alt_[i] * ct + bx_ * ce;
  const float yl = d * cos_alt_[i] * st + bx_ * se;
  const float zl = d * sin_alt_[i] + bz_;
  x = 1e-3F * (r_[0] * xl + r_[1] * yl + r_[2] * zl + t_[0]);
  y = 1e-3F * (r_[3] * xl + r_[4] * yl + r_[5] * zl + t_[1]);
  z = 1e-3F * (r_[6] * xl + r_[7] * yl + r_[8] * zl + t_[2]);
}

template <int Returns, class Pixel>
void OusterDecoder::column(const std::uint8_t* px, int mid, std::uint32_t t_ns, Pixel pixel) noexcept {
  const auto m = static_cast<std::size_t>(mid);
  const auto h = static_cast<std::size_t>(h_);
  const float ce = cos_enc_[m], se = sin_enc_[m];
  const float* k = dir_.data();
  float* dx = dx_.data();
  float* dy = dy_.data();
  float* dz = dz_.data();
  // This column's direction per beam (a loop the compiler vectorises).
  for (std::size_t i = 0; i < h; ++i) {
    dx[i] = ce * k[i] + se * k[h + i] + k[2 * h + i];
    dy[i] = ce * k[3 * h + i] + se * k[4 * h + i] + k[5 * h + i];
    dz[i] = ce * k[6 * h + i] + se * k[7 * h + i] + k[8 * h + i];
  }
  // The beam origin's offset (bx along the encoder angle, bz up), in the sensor frame [m].
  const float lx = bx_ * ce, ly = bx_ * se, lz = bz_;
  const float ox = 1e-3F * (r_[0] * lx + r_[1] * ly + r_[2] * lz + t_[0]);
  const float oy = 1e-3F * (r_[3] * lx + r_[4] * ly + r_[5] * lz + t_[1]);
  const float oz = 1e-3F * (r_[6] * lx + r_[7] * ly + r_[8] * lz + t_[2]);
  const float n0 = n_;
  const std::size_t stride = px_bytes_;
  FrameAccumulator::Writer w;
  if (!acc_.writer(h * Returns, w)) {
    // Near the frame's bound: checked appends.
    for (std::size_t i = 0; i < h; ++i, px += stride) {
      for (int ret = 0; ret < Returns; ++ret) {
        std::uint32_t r;
        float inten;
        pixel(px, ret, r, inten);
        const float d = static_cast<float>(r) - n0;
        if (r != 0) acc_.add(d * dx[i] + ox, d * dy[i] + oy, d * dz[i] + oz, inten, static_cast<std::uint16_t>(i), t_ns);
      }
    }
    return;
  }
  // Every pixel is written at the next index; only one with a range advances it (no branch per point).
  for (std::size_t i = 0; i < h; ++i, px += stride) {
    for (int ret = 0; ret < Returns; ++ret) {
      std::uint32_t r;
      float inten;
      pixel(px, ret, r, inten);
      const float d = static_cast<float>(r) - n0;
      const std::size_t j = w.n;
      w.x[j] = d * dx[i] + ox;
      w.y[j] = d * dy[i] + oy;
      w.z[j] = d * dz[i] + oz;
      w.intensity[j] = inten;
      w.ring[j] = static_cast<std::uint16_t>(i);
      w.t_ns[j] = t_ns;
      w.n += r != 0 ? 1U : 0U;
    }
  }
  acc_.commit(w);
}

void OusterDecoder::finish_frame() noexcept {
  if (!acc_.active()) return;
  const int expected = md_.window_columns();
  if (received_ < expected) lost_ += static_cast<std::uint64_t>((expected - received_ + cpp_ - 1) / cpp_);
  acc_.finish(static_cast<float>(received_) / static_cast<float>(expected));
  have_finished_ = true;
  finished_id_ = static_cast<std::uint16_t>(acc_.frame_id());
}

void OusterDecoder::flush() noexcept { finish_frame(); }

std::optional<RefusalReason> OusterDecoder::feed(const std::uint8_t* data, std::size_t size, std::int64_t host_ns) noexcept {
  if (data == nullptr || size < std::min<std::size_t>(packet_bytes_, 64)) return RefusalReason::kTooShort;
  if (size != packet_bytes_) return RefusalReason::kWrongSize;
  const bool legacy = md_.profile == OusterProfile::kLegacy;
  std::uint16_t frame_id = 0;
  if (legacy) {
    frame_id = bytes::u16(data + 10);
  } else {
    // Packet header: u16 packet_type (1 = lidar data), u16 frame_id, u24 init_id, u40 serial, ...
    if (bytes::u16(data) != 1) return RefusalReason::kBadHeader;
    frame_id = bytes::u16(data + 2);
  }
  // Validate every column before touching the frame, so a refused packet leaves no trace.
  for (int c = 0; c < cpp_; ++c) {
    const std::uint8_t* col = data + header_bytes_ + static_cast<std::size_t>(c) * col_bytes_;
    if (bytes::u16(col + 8) >= w_) return RefusalReason::kBadField;
    if (legacy && bytes::u16(col + 10) != frame_id) return RefusalReason::kBadField;
  }

  // Frame assembly by frame id. A packet of the frame just finished (late or
  // duplicated) is ignored; any other id starts a new frame, which also covers
  // a sensor restart (frame id reset) and a lost frame end.
  if (acc_.active() && frame_id != acc_.frame_id()) {
    if (have_finished_ && frame_id == finished_id_) {
      ++ignored_;
      acc_.touch(host_ns);
      return std::nullopt;
    }
    finish_frame();
  }
  if (!acc_.active()) {
    if (have_finished_ && frame_id == finished_id_) {
      ++ignored_;
      return std::nullopt;
    }
    const std::int64_t ts = static_cast<std::int64_t>(bytes::u64(data + header_bytes_));
    acc_.start(frame_id, ts, host_ns);
    first_ts_ = ts;
    std::fill(seen_.begin(), seen_.end(), std::uint8_t{0});
    received_ = 0;
  }
  acc_.touch(host_ns);

  const int win0 = md_.column_window[0];
  const int win_w = md_.window_columns();
  bool fresh = false;
  for (int c = 0; c < cpp_; ++c) {
    const std::uint8_t* col = data + header_bytes_ + static_cast<std::size_t>(c) * col_bytes_;
    const std::int64_t ts = static_cast<std::int64_t>(bytes::u64(col));
    const int mid = bytes::u16(col + 8);
    const bool valid = legacy ? bytes::u32(col + col_bytes_ - 4) == kLegacyValid : (bytes::u16(col + 10) & 1U) != 0;
    if (!valid) continue;
    if (((mid - win0 + w_) % w_) >= win_w) continue;  // outside the column window
    auto& seen = seen_[static_cast<std::size_t>(mid)];
    if (seen) continue;  // duplicate column
    seen = 1;
    fresh = true;
    ++received_;
    last_mid_ = mid;
    last_host_ns_ = host_ns;
    // Unsigned difference: any 64-bit stamps, no overflow; earlier columns (reordering) get 0.
    const std::uint64_t dt = static_cast<std::uint64_t>(ts) - static_cast<std::uint64_t>(first_ts_);
    const auto t_ns = dt > 0xFFFFFFFFULL ? (dt >> 63 ? 0U : 0xFFFFFFFFU) : static_cast<std::uint32_t>(dt);
    const std::uint8_t* px = col + (legacy ? 16 : 12);
    switch (md_.profile) {
      case OusterProfile::kLegacy:
        // u32 range (20 bits, mm), u16 reflectivity, u16 signal, u16 near-ir, u16 unused
        column<1>(px, mid, t_ns, [](const std::uint8_t* q, int, std::uint32_t& r, float& v) {
          r = bytes::u32(q) & 0xFFFFFU;
          v = static_cast<float>(bytes::u16(q + 4));
        });
        break;
      case OusterProfile::kRng19Rfl8Sig16Nir16:
        // u32 range (19 bits, mm), u8 reflectivity, u8 -, u16 signal, u16 near-ir, u16 -
        column<1>(px, mid, t_ns, [](const std::uint8_t* q, int, std::uint32_t& r, float& v) {
          r = bytes::u32(q) & 0x7FFFFU;
          v = static_cast<float>(q[4]);
        });
        break;
      case OusterProfile::kRng19Rfl8Sig16Nir16Dual: {
        // return 1: range 19 bits in bytes 0-2, reflectivity byte 3; return 2: bytes 4-6, byte 7;
        // then u16 signal 1, u16 signal 2, u16 near-ir, u16 -
        auto ret = [](const std::uint8_t* q, int k, std::uint32_t& r, float& v) {
          r = bytes::u32(q + 4 * k) & 0x7FFFFU;
          v = static_cast<float>(q[4 * k + 3]);
        };
        if (opt_.second_return) column<2>(px, mid, t_ns, ret);
        else column<1>(px, mid, t_ns, ret);
        break;
      }
      case OusterProfile::kRng15Rfl8Nir8:
        // u16 range (15 bits, 8 mm units), u8 reflectivity, u8 near-ir
        column<1>(px, mid, t_ns, [](const std::uint8_t* q, int, std::uint32_t& r, float& v) {
          r = (bytes::u16(q) & 0x7FFFU) * 8U;
          v = static_cast<float>(q[2]);
        });
        break;
    }
  }
  if (!fresh) ++ignored_;
  if (received_ >= win_w) finish_frame();
  return std::nullopt;
}

}  // namespace rt
