#include "sim/spin_packets.hpp"

#include <algorithm>
#include <ctime>

namespace rt::sim {
namespace {
inline void put(std::uint8_t* p, std::uint64_t v, int bytes) noexcept {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
constexpr std::size_t kVelodyneBytes = 1206, kVelodyneBlock = 100;
constexpr std::size_t kPandar64Bytes = 1198, kPandar64Header = 8, kPandar64Block = 2 + 64 * 3;

// The distance field of a pixel: its range in the format's unit (0: no return).
std::uint64_t raw_distance(const SensorModel& m, const FrameRender& f, std::size_t i) noexcept {
  const double raw = static_cast<double>(f.range_mm[i]) / m.distance_unit_mm;
  return static_cast<std::uint64_t>(std::min(65535.0, raw + 0.5));
}

// Azimuth of column c's first firing [0.01 deg] (the turn starts at kTurnStartDeg).
std::uint64_t column_azimuth(const SensorModel& m, int c) noexcept {
  const auto start = static_cast<long long>(kTurnStartDeg * 100.0);
  return static_cast<std::uint64_t>(start + (36000LL * c + m.columns_per_frame / 2) / m.columns_per_frame) % 36000U;
}

void prepare(const SensorModel& m, std::size_t size, PacketBatch& out) {
  const auto n = static_cast<std::size_t>(m.columns_per_frame / m.columns_per_packet);
  out.packet_size = size;
  out.bytes.assign(n * size, 0);
  out.release_ns.resize(n);
}
}  // namespace

std::size_t spin_packet_size(const SensorModel& m) noexcept {
  return m.family == Family::kVelodyne ? kVelodyneBytes : kPandar64Bytes;
}

void encode_velodyne_packets(const SensorModel& m, const FrameRender& f, PacketBatch& out) noexcept {
  prepare(m, kVelodyneBytes, out);
  const int lasers = m.pixels_per_column, cpb = m.columns_per_block;
  const std::int64_t last_fire = *std::max_element(m.fire_ns.begin(), m.fire_ns.end());
  for (std::size_t p = 0; p < out.count(); ++p) {
    std::uint8_t* pk = out.bytes.data() + p * kVelodyneBytes;
    const int c0 = static_cast<int>(p) * m.columns_per_packet;
    for (int b = 0; b < m.blocks_per_packet; ++b) {
      std::uint8_t* blk = pk + static_cast<std::size_t>(b) * kVelodyneBlock;
      const int c = c0 + b * cpb;
      blk[0] = 0xFF;
      blk[1] = 0xEE;
      put(blk + 2, column_azimuth(m, c), 2);
      std::uint8_t* slot = blk + 4;
      for (int s = 0; s < cpb; ++s) {
        for (int l = 0; l < lasers; ++l, slot += 3) {
          const auto i = static_cast<std::size_t>((c + s) * lasers + l);
          put(slot, raw_distance(m, f, i), 2);
          slot[2] = f.reflectivity[i];
        }
      }
    }
    const std::int64_t t0 = f.rotation_start_ns + m.column_offset_ns(c0);
    put(pk + 1200, static_cast<std::uint64_t>((t0 / 1000) % (3600LL * 1000000LL)), 4);
    pk[1204] = 0x37;                              // strongest return
    pk[1205] = m.model == "VLP16" ? 0x22 : 0x28;  // VLP-16, VLP-32C
    out.release_ns[p] = f.rotation_start_ns + m.column_offset_ns(c0 + m.columns_per_packet - 1) + last_fire;
  }
}

void encode_hesai_packets(const SensorModel& m, const FrameRender& f, PacketBatch& out) noexcept {
  prepare(m, kPandar64Bytes, out);
  const int lasers = m.pixels_per_column;
  const std::size_t tail = kPandar64Header + static_cast<std::size_t>(m.blocks_per_packet) * kPandar64Block;
  for (std::size_t p = 0; p < out.count(); ++p) {
    std::uint8_t* pk = out.bytes.data() + p * kPandar64Bytes;
    const int c0 = static_cast<int>(p) * m.columns_per_packet;
    pk[0] = 0xEE;
    pk[1] = 0xFF;
    pk[2] = static_cast<std::uint8_t>(lasers);
    pk[3] = static_cast<std::uint8_t>(m.blocks_per_packet);
    pk[4] = 0;  // first block return
    pk[5] = static_cast<std::uint8_t>(m.distance_unit_mm);
    pk[6] = 1;  // returns
    pk[7] = 0;  // flags
    for (int b = 0; b < m.blocks_per_packet; ++b) {
      std::uint8_t* blk = pk + kPandar64Header + static_cast<std::size_t>(b) * kPandar64Block;
      const int c = c0 + b;
      put(blk, column_azimuth(m, c), 2);
      std::uint8_t* unit = blk + 2;
      for (int l = 0; l < lasers; ++l, unit += 3) {
        const auto i = static_cast<std::size_t>(c * lasers + l);
        put(unit, raw_distance(m, f, i), 2);
        unit[2] = f.reflectivity[i];
      }
    }
    const std::int64_t t0 = f.rotation_start_ns + m.column_offset_ns(c0);
    put(pk + tail + 8, static_cast<std::uint64_t>(std::llround(60.0 * m.frame_rate_hz)), 2);  // motor speed [rpm]
    put(pk + tail + 10, static_cast<std::uint64_t>((t0 % 1000000000LL) / 1000), 4);
    pk[tail + 14] = 0x37;  // strongest return
    pk[tail + 15] = 0x42;  // factory information
    const std::time_t secs = static_cast<std::time_t>(t0 / 1000000000LL);
    std::tm tm{};
    gmtime_r(&secs, &tm);
    std::uint8_t* utc = pk + tail + 16;
    utc[0] = static_cast<std::uint8_t>(tm.tm_year);  // years since 1900
    utc[1] = static_cast<std::uint8_t>(tm.tm_mon + 1);
    utc[2] = static_cast<std::uint8_t>(tm.tm_mday);
    utc[3] = static_cast<std::uint8_t>(tm.tm_hour);
    utc[4] = static_cast<std::uint8_t>(tm.tm_min);
    utc[5] = static_cast<std::uint8_t>(tm.tm_sec);
    put(pk + tail + 22, static_cast<std::uint64_t>(f.frame_index) * out.count() + p, 4);  // UDP sequence
    out.release_ns[p] = f.rotation_start_ns + m.column_offset_ns(c0 + m.columns_per_packet - 1);
  }
}

}  // namespace rt::sim
