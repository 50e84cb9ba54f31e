#include "ingest/decoding_frame_source.hpp"

#include <chrono>

#include "ingest/clock.hpp"

namespace rt {

DecodingFrameSource::DecodingFrameSource(std::unique_ptr<PacketStream> stream, std::unique_ptr<ScanDecoder> decoder,
                                         DecodingSourceOptions options)
    : stream_(std::move(stream)), decoder_(std::move(decoder)), opt_(std::move(options)) {}

std::string DecodingFrameSource::describe() const {
  return opt_.description.empty() ? decoder_->describe() : opt_.description + ": " + decoder_->describe();
}

std::int64_t DecodingFrameSource::frame_due_steady_ns() const noexcept {
  const std::int64_t due = decoder_->frame_due_host_ns();
  if (due <= 0) return 0;
  // Live packets are stamped on CLOCK_REALTIME: carried over to the monotonic clock.
  return due - realtime_ns() + steady_ns();
}

bool DecodingFrameSource::take(Frame& frame) noexcept {
  while (decoder_->pop_frame(frame)) {
    if (opt_.replay) frame.last_packet_host_ns = counters_.last_packet_host_ns.load(std::memory_order_relaxed);
    if (frame.completeness < opt_.complete_threshold) {
      counters_.frames_incomplete.fetch_add(1, std::memory_order_relaxed);
      if (opt_.incomplete == IncompletePolicy::kDrop) {
        counters_.frames_dropped_incomplete.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
    }
    counters_.frames_assembled.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  return false;
}

void DecodingFrameSource::count_drops() noexcept {
  std::uint64_t dropped = decoder_->packets_lost();
  if (opt_.stream_drops) dropped += opt_.stream_drops();
  counters_.packets_dropped.store(dropped, std::memory_order_relaxed);
  counters_.damaged_at_byte.store(stream_->damaged_at_byte(), std::memory_order_relaxed);
}

SourceStatus DecodingFrameSource::next(Frame& frame, std::chrono::milliseconds timeout) {
  if (take(frame)) return SourceStatus::kFrame;
  if (ended_) return SourceStatus::kEnd;
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  // The time left, rounded up to whole milliseconds: rounded down, the last
  // fraction of a millisecond before the deadline became a zero timeout, and
  // the stream was polled without waiting until the deadline passed (tens
  // of thousands of recvmmsg + poll calls a second on a live socket).
  auto left = timeout;
  // The clock is read after the stream returned without a packet and every
  // kClockEvery packets (a live stream blocks only between its batches, so
  // the time left passed meanwhile is stale by a few packets' decode only);
  // the drop count is refreshed as often and whenever next() returns.
  constexpr unsigned kClockEvery = 16;
  unsigned packets = 0;
  Packet p;
  for (;;) {
    const PacketStatus st = stream_->next(p, left);
    if (st == PacketStatus::kEnd) {
      decoder_->flush();
      ended_ = true;
      count_drops();
      return take(frame) ? SourceStatus::kFrame : SourceStatus::kEnd;
    }
    if (st == PacketStatus::kPacket) {
      if (opt_.port != 0 && p.dst_port != 0 && p.dst_port != opt_.port) {
        counters_.packets_other_port.store(counters_.packets_other_port.load(std::memory_order_relaxed) + 1,
                                           std::memory_order_relaxed);
        counters_.last_other_port.store(p.dst_port, std::memory_order_relaxed);
        counters_.last_other_bytes.store(static_cast<std::uint32_t>(p.size), std::memory_order_relaxed);
        continue;
      }
      // One writer (this thread): a load and a store, no locked read-modify-write.
      counters_.packets_received.store(counters_.packets_received.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      counters_.last_packet_host_ns.store(opt_.replay ? realtime_ns() : p.host_time_ns, std::memory_order_relaxed);
      if (const auto r = decoder_->feed(p.data, p.size, p.host_time_ns)) {
        counters_.refuse(*r);
        counters_.last_refused_bytes.store(static_cast<std::uint32_t>(p.size), std::memory_order_relaxed);
      }
      if (take(frame)) {
        count_drops();
        return SourceStatus::kFrame;
      }
      if (++packets < kClockEvery && timeout.count() > 0) continue;
      packets = 0;
      count_drops();
    }
    const auto now = Clock::now();
    if (now >= deadline) {
      count_drops();
      return SourceStatus::kTimeout;
    }
    left = std::chrono::ceil<std::chrono::milliseconds>(deadline - now);
  }
}

}  // namespace rt
