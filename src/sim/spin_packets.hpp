// Velodyne and Hesai data packets from a rendered frame (a full turn from
// azimuth 180 deg, whole packets: 1800 firing sequences a frame fill 75
// VLP-16, 150 VLP-32C or 300 Pandar64 packets).
//
// Velodyne (VLP-16 / VLP-32C user manuals), 1206 B: 12 blocks of 100 B (bytes
// FF EE, u16 azimuth [0.01 deg] of the block's first firing, 32 x (u16
// distance [2 mm VLP-16, 4 mm VLP-32C], u8 reflectivity): VLP-16 two 16-laser
// sequences, VLP-32C one of 32), u32 timestamp [us past the hour] of the first
// firing of the packet, return mode 0x37 (strongest), product id (0x22 VLP-16,
// 0x28 VLP-32C). All little-endian.
// Hesai Pandar64 (user manual), 1198 B: 8 B header (EE FF, 64 lasers, 6
// blocks, first block return 0, distance unit 4 [mm], 1 return, flags 0), 6
// blocks of (u16 azimuth [0.01 deg], 64 x (u16 distance [4 mm], u8
// reflectivity)), 26 B tail (5 reserved, high-temperature flag, 2 reserved,
// u16 motor speed [rpm], u32 timestamp [us within the second], return mode
// 0x37, factory 0x42, UTC year - 1900 / month / day / hour / minute / second,
// u32 UDP sequence).
// A packet is released at the time of its last firing.
#pragma once

#include "sim/ouster_packets.hpp"

namespace rt::sim {

std::size_t spin_packet_size(const SensorModel& m) noexcept;
void encode_velodyne_packets(const SensorModel& m, const FrameRender& f, PacketBatch& out) noexcept;
void encode_hesai_packets(const SensorModel& m, const FrameRender& f, PacketBatch& out) noexcept;

}  // namespace rt::sim
