// A source of raw sensor packets (UDP payloads): a live socket, a capture
// replay, or the simulator. Decoders and frame assembly sit behind it, so every
// source shares one decode path.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace rt {

struct Packet {
  const std::uint8_t* data = nullptr;  // valid until the next call to next()
  std::size_t size = 0;
  std::int64_t host_time_ns = 0;  // receive time, CLOCK_REALTIME [ns]
  std::uint16_t dst_port = 0;     // UDP destination port, 0 if unknown
};

enum class PacketStatus : std::uint8_t { kPacket = 0, kTimeout, kEnd };

class PacketStream {
 public:
  virtual ~PacketStream() = default;
  virtual PacketStatus next(Packet& packet, std::chrono::milliseconds timeout) = 0;
  // A capture replay whose file is cut off or corrupted: the byte offset of
  // the first record that could not be read (-1 = none), and a sentence
  // saying where and why (empty = none).
  virtual std::int64_t damaged_at_byte() const noexcept { return -1; }
  virtual std::string damage() const { return {}; }
};

}  // namespace rt
