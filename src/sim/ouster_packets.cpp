#include "sim/ouster_packets.hpp"

#include <algorithm>
#include <cstring>

#include "sim/spin_packets.hpp"

namespace rt::sim {
namespace {
inline void put(std::uint8_t* p, std::uint64_t v, int bytes) noexcept {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
constexpr std::size_t kHeader = 32, kFooter = 32, kColHeader = 12, kLegacyColHeader = 16, kLegacyStatus = 4, kPixel = 12;
}  // namespace

std::size_t ouster_packet_size(const SensorModel& m) noexcept {
  if (m.spinning()) return spin_packet_size(m);
  const auto px = static_cast<std::size_t>(m.pixels_per_column), cpp = static_cast<std::size_t>(m.columns_per_packet);
  if (m.profile == UdpProfile::kLegacy) return cpp * (kLegacyColHeader + px * kPixel + kLegacyStatus);
  return kHeader + cpp * (kColHeader + px * kPixel) + kFooter;
}

void encode_frame_packets(const SensorModel& m, const FrameRender& f, PacketBatch& out) noexcept {
  if (m.family == Family::kVelodyne) {
    encode_velodyne_packets(m, f, out);
    return;
  }
  if (m.family == Family::kHesai) {
    encode_hesai_packets(m, f, out);
    return;
  }
  const std::size_t size = ouster_packet_size(m);
  const int cpp = m.columns_per_packet, px = m.pixels_per_column;
  const int first_packet = m.window_first / cpp, last_packet = m.window_last / cpp;
  const auto n = static_cast<std::size_t>(last_packet - first_packet + 1);
  out.packet_size = size;
  out.bytes.assign(n * size, 0);
  out.release_ns.resize(n);
  const bool legacy = m.profile == UdpProfile::kLegacy;
  for (int p = first_packet; p <= last_packet; ++p) {
    std::uint8_t* pk = out.bytes.data() + static_cast<std::size_t>(p - first_packet) * size;
    std::uint8_t* col = pk;
    if (!legacy) {
      put(pk + 0, 0x1, 2);  // packet_type: lidar data
      put(pk + 2, f.frame_id, 2);
      put(pk + 4, m.init_id, 3);
      put(pk + 7, m.serial, 5);
      col += kHeader;
    }
    for (int c = 0; c < cpp; ++c) {
      const int mid = p * cpp + c;
      const std::int64_t ts = f.rotation_start_ns + m.column_offset_ns(mid);
      const bool valid = mid >= m.window_first && mid <= m.window_last && mid < m.columns_per_frame;
      put(col + 0, static_cast<std::uint64_t>(ts), 8);
      put(col + 8, static_cast<std::uint64_t>(mid), 2);
      std::uint8_t* pix;
      if (legacy) {
        put(col + 10, f.frame_id, 2);
        put(col + 12, static_cast<std::uint64_t>(mid) * 90112U / static_cast<std::uint64_t>(m.columns_per_frame), 4);
        pix = col + kLegacyColHeader;
      } else {
        put(col + 10, valid ? 1U : 0U, 2);
        pix = col + kColHeader;
      }
      if (valid) {
        const auto base = static_cast<std::size_t>((mid - m.window_first) * px);
        for (int b = 0; b < px; ++b, pix += kPixel) {
          const std::size_t i = base + static_cast<std::size_t>(b);
          if (legacy) {
            put(pix + 0, f.range_mm[i] & 0xFFFFFU, 4);
            put(pix + 4, f.reflectivity[i], 2);
            put(pix + 6, f.signal[i], 2);
            put(pix + 8, f.nir[i], 2);
          } else {
            put(pix + 0, f.range_mm[i] & 0x7FFFFU, 4);
            pix[4] = f.reflectivity[i];
            put(pix + 6, f.signal[i], 2);
            put(pix + 8, f.nir[i], 2);
          }
        }
      } else {
        pix += static_cast<std::size_t>(px) * kPixel;
      }
      if (legacy) {
        put(pix, valid ? 0xFFFFFFFFU : 0U, 4);
        pix += kLegacyStatus;
      }
      col = pix;
    }
    const int last_mid = std::min(p * cpp + cpp - 1, m.columns_per_frame - 1);
    out.release_ns[static_cast<std::size_t>(p - first_packet)] = f.rotation_start_ns + m.column_offset_ns(last_mid);
  }
}

}  // namespace rt::sim
