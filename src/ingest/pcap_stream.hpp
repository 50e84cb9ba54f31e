// Capture replay through libpcap: pcap and pcapng files, UDP payloads filtered
// by destination port, paced as recorded, by a speed factor, or as fast as
// possible, optionally in a loop.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/packet_stream.hpp"

namespace rt {

struct PcapReplayOptions {
  std::string path;    // .pcap / .pcapng file
  int port = 0;        // UDP destination port to keep; 0 = every UDP packet
  double speed = 1.0;  // 1 = original pacing, 2 = twice as fast, 0 = as fast as possible
  bool loop = false;   // start again at the end of the file
};

// Where the UDP payload of one captured link-layer frame lies. Returns false
// for anything that is not a whole UDP datagram over IPv4/IPv6 (ARP, TCP,
// IPv4 fragments, truncated records). Never reads outside [frame, frame+caplen).
struct UdpView {
  const std::uint8_t* payload = nullptr;
  std::size_t size = 0;
  std::uint16_t dst_port = 0;
  bool fragment = false;  // an IPv4 fragment (not reassembled)
};
bool extract_udp(int linktype, const std::uint8_t* frame, std::size_t caplen, UdpView& out) noexcept;

class PcapPacketStream final : public PacketStream {
 public:
  // Throws std::runtime_error naming the file when it cannot be opened.
  explicit PcapPacketStream(PcapReplayOptions options);
  // Reads a capture held in memory (the fuzz target); no pacing, no loop.
  PcapPacketStream(const std::uint8_t* data, std::size_t size);
  ~PcapPacketStream() override;
  PcapPacketStream(const PcapPacketStream&) = delete;
  PcapPacketStream& operator=(const PcapPacketStream&) = delete;

  // host_time_ns of a packet is its record time in the capture (shifted by the
  // capture's length on every loop, so it keeps increasing).
  PacketStatus next(Packet& packet, std::chrono::milliseconds timeout) override;

  std::uint64_t skipped_fragments() const noexcept { return fragments_; }
  std::uint64_t records() const noexcept { return records_; }
  // The first record libpcap could not read (cut off at the end of the file,
  // or a corrupted record header): the replay ends there, after every record
  // before it. Byte offset of that record in the file, -1 = none.
  std::int64_t damaged_at_byte() const noexcept override { return damaged_at_; }
  // "byte OFFSET (record N): libpcap's reason", empty = none.
  std::string damage() const override { return damage_; }

 private:
  void open();
  bool read_next() noexcept;  // fills pending_*; false at end of file

  PcapReplayOptions opt_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::uint8_t> buf_;
  std::size_t pending_size_ = 0;
  std::uint16_t pending_port_ = 0;
  std::int64_t pending_rec_ns_ = 0;
  bool has_pending_ = false;
  bool pacing_started_ = false;
  std::int64_t first_rec_ns_ = -1, last_rec_ns_ = 0, loop_offset_ns_ = 0;
  std::int64_t wall_base_ns_ = 0, rec_base_ns_ = 0;  // pacing anchor (steady clock vs record time)
  std::uint64_t fragments_ = 0, records_ = 0;
  std::int64_t damaged_at_ = -1;
  std::string damage_;
};

}  // namespace rt
