// The FrameSource every packet-based source shares: PacketStream -> decoder
// (with its frame assembly) -> frames, with the ingest counters.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "core/ingest_types.hpp"
#include "core/packet_stream.hpp"
#include "ingest/scan_decoder.hpp"

namespace rt {

enum class IncompletePolicy : std::uint8_t {
  kPublish = 0,  // publish with Frame::completeness < 1
  kDrop,         // drop (counted in frames_dropped_incomplete)
};

struct DecodingSourceOptions {
  IncompletePolicy incomplete = IncompletePolicy::kPublish;
  // A frame below this completeness counts as incomplete [0..1].
  float complete_threshold = 0.999F;
  // Replays stamp packets with their record time; the frame's
  // last_packet_host_ns is then the host clock at delivery instead.
  bool replay = false;
  int port = 0;  // keep only packets to this UDP port (0 = all); the stream may filter already
  std::string description;
  // Extra drops known to the stream (e.g. kernel socket overflows); may be empty.
  std::function<std::uint64_t()> stream_drops;
};

class DecodingFrameSource final : public FrameSource {
 public:
  DecodingFrameSource(std::unique_ptr<PacketStream> stream, std::unique_ptr<ScanDecoder> decoder, DecodingSourceOptions options);

  SourceStatus next(Frame& frame, std::chrono::milliseconds timeout) override;
  const IngestCounters& counters() const noexcept override { return counters_; }
  std::string describe() const override;
  std::size_t max_points_per_frame() const noexcept override { return decoder_->max_points_per_frame(); }
  std::string damage() const override { return stream_->damage(); }

  std::uint64_t packets_ignored() const noexcept { return decoder_->packets_ignored(); }
  // CLOCK_MONOTONIC time [ns] before which the frame under assembly cannot be
  // complete (ScanDecoder::frame_due_host_ns, from the receive stamps of a
  // live stream); 0 when unknown. For the stream's hold (UdpPacketStream::set_hold).
  std::int64_t frame_due_steady_ns() const noexcept;

 private:
  // A finished frame from the decoder, after the incomplete-frame policy. True = deliver.
  bool take(Frame& frame) noexcept;
  void count_drops() noexcept;  // packets_dropped: the decoder's losses and the stream's drops

  std::unique_ptr<PacketStream> stream_;
  std::unique_ptr<ScanDecoder> decoder_;
  DecodingSourceOptions opt_;
  IngestCounters counters_;
  bool ended_ = false;
};

}  // namespace rt
