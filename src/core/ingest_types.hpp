// What the ingest room hands to the pipeline: frames, and counters of what it
// received, refused and dropped. Counters are atomics written by the ingest
// thread and read by the diagnostics publisher.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/frame.hpp"

namespace rt {

// Why a packet was refused by a decoder. Append new reasons before kCount.
enum class RefusalReason : std::uint8_t {
  kTooShort = 0,  // shorter than the smallest packet of the format
  kWrongSize,     // size does not match the configured format
  kBadHeader,     // magic bytes / packet type / header fields invalid
  kBadChecksum,   // CRC or status words invalid
  kBadField,      // a field out of its valid range (column id, azimuth, ...)
  kForeign,       // a packet of another sensor or format
  kCount
};
inline constexpr std::size_t kNumRefusalReasons = static_cast<std::size_t>(RefusalReason::kCount);

inline const char* refusal_name(RefusalReason r) noexcept {
  switch (r) {
    case RefusalReason::kTooShort: return "too_short";
    case RefusalReason::kWrongSize: return "wrong_size";
    case RefusalReason::kBadHeader: return "bad_header";
    case RefusalReason::kBadChecksum: return "bad_checksum";
    case RefusalReason::kBadField: return "bad_field";
    case RefusalReason::kForeign: return "foreign";
    case RefusalReason::kCount: break;
  }
  return "unknown";
}

struct IngestCounters {
  std::atomic<std::uint64_t> packets_received{0};
  std::atomic<std::uint64_t> packets_dropped{0};  // lost (sequence gaps) or dropped by the socket
  std::array<std::atomic<std::uint64_t>, kNumRefusalReasons> packets_refused{};
  std::atomic<std::uint64_t> frames_assembled{0};
  std::atomic<std::uint64_t> frames_incomplete{0};
  std::atomic<std::uint64_t> frames_dropped_incomplete{0};
  std::atomic<std::int64_t> last_packet_host_ns{0};  // CLOCK_REALTIME of the newest packet
  std::atomic<std::uint32_t> last_refused_bytes{0};  // size of the newest refused packet
  // Packets to another UDP port than source.port (not decoded, not received).
  std::atomic<std::uint64_t> packets_other_port{0};
  std::atomic<std::uint32_t> last_other_port{0}, last_other_bytes{0};
  // A replayed capture cut off or corrupted: byte offset of its first
  // unreadable record (-1 = none). FrameSource::damage() says more.
  std::atomic<std::int64_t> damaged_at_byte{-1};

  void refuse(RefusalReason r) noexcept { packets_refused[static_cast<std::size_t>(r)].fetch_add(1, std::memory_order_relaxed); }
  std::uint64_t refused_total() const noexcept {
    std::uint64_t n = 0;
    for (const auto& c : packets_refused) n += c.load(std::memory_order_relaxed);
    return n;
  }
};

enum class SourceStatus : std::uint8_t {
  kFrame = 0,  // a frame was written
  kTimeout,    // nothing complete within the timeout; call again
  kEnd,        // a finite source (replay without loop) has no more frames
};

// A producer of assembled frames: live UDP, capture replay, PCD folder, simulator.
// next() is called from the ingest thread only.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Writes the next frame into `frame` (reusing its capacity). Blocks at most `timeout`.
  virtual SourceStatus next(Frame& frame, std::chrono::milliseconds timeout) = 0;
  virtual const IngestCounters& counters() const noexcept = 0;
  virtual std::string describe() const = 0;
  // Upper bound of points in a frame, so the pipeline can preallocate.
  virtual std::size_t max_points_per_frame() const noexcept = 0;
  // Where and why a finite source's data is damaged (a capture cut off or
  // corrupted; counters().damaged_at_byte is then >= 0); empty = not damaged.
  // Called from the ingest thread, or after it ended.
  virtual std::string damage() const { return {}; }
};

}  // namespace rt
