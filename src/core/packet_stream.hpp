// A source of raw sensor packets (UDP payloads): a live socket, a capture
// replay, or the simulator. Decoders and frame assembly sit behind it, so every
// source shares one decode path.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace rt {

struct Packet {
  const std::uint8_t* data = nullptr;  // valid until the next call to next()
  std::size_t size = 0;
  std::int64_t host_time_ns = 0;       // receive time, CLOCK_REALTIME [ns]
  std::uint16_t dst_port = 0;          // UDP destination port, 0 if unknown
};

enum class PacketStatus : std::uint8_t { kPacket = 0, kTimeout, kEnd };

class PacketStream {
 public:
  virtual ~PacketStream() = default;
  virtual PacketStatus next(Packet& packet, std::chrono::milliseconds timeout) = 0;
};

}  // namespace rt
