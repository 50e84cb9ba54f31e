// Ouster lidar packets ("Sensor Data" UDP format, firmware user manual) from a
// rendered frame. Only the packets that hold window columns are sent (a real
// sensor with a column window does the same); window columns are valid, the
// other columns of those packets carry status 0 and no data.
//
// RNG19_RFL8_SIG16_NIR16: 32 B packet header (u16 packet_type = 0x1, u16
// frame_id, u24 init_id, u40 serial, rest 0), columns_per_packet blocks of
// 12 B column header (u64 timestamp [ns], u16 measurement_id, u16 status,
// bit 0 = valid) + pixels x 12 B (u32 range [mm] in the low 19 bits, u8
// reflectivity, u8 pad, u16 signal, u16 NIR, u16 pad), 32 B footer (0).
// LEGACY: blocks of 16 B header (u64 timestamp, u16 measurement_id, u16
// frame_id, u32 encoder count of 90112 a turn) + pixels x 12 B (u32 range in the
// low 20 bits, u16 reflectivity, u16 signal, u16 NIR, u16 pad) + u32 status
// (0xFFFFFFFF valid). All little-endian.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/sensor_model.hpp"
#include "sim/simulator.hpp"

namespace rt::sim {

std::size_t ouster_packet_size(const SensorModel& m) noexcept;  // a Velodyne / Hesai preset: its packet size

// All packets of one frame, back to back in `bytes`.
struct PacketBatch {
  std::size_t packet_size = 0;
  std::vector<std::uint8_t> bytes;
  std::vector<std::int64_t> release_ns;  // sensor time of each packet's last column [ns]
  std::size_t count() const noexcept { return release_ns.size(); }
  const std::uint8_t* packet(std::size_t i) const noexcept { return bytes.data() + i * packet_size; }
};

// Encodes a frame into packets (buffers reused): Ouster packets, or for a
// Velodyne / Hesai preset that family's packets (sim/spin_packets.hpp).
void encode_frame_packets(const SensorModel& m, const FrameRender& f, PacketBatch& out) noexcept;

}  // namespace rt::sim
