// Live UDP receive: one socket bound to an address and port, optionally joined
// to a multicast group, drained in batches with recvmmsg(2), each datagram
// stamped by the kernel (SO_TIMESTAMPNS) and socket overflows counted
// (SO_RXQ_OVFL).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/packet_stream.hpp"

namespace rt {

struct UdpOptions {
  std::string bind_address = "0.0.0.0";  // local IPv4 address
  int port = 7502;                       // UDP port
  std::string multicast_group;           // IPv4 group to join; empty = unicast/broadcast
  int receive_buffer_bytes = 8 << 20;    // SO_RCVBUF request [bytes]; 0 = system default
  int batch = 32;                        // datagrams per recvmmsg call
  std::size_t max_datagram = 65536;      // [bytes]
  // After a batch that did not fill, wait this long before the next receive so
  // datagrams accumulate and one recvmmsg takes many [us]; 0 = receive at once.
  // Adds at most this latency (frames take 50-100 ms); the socket buffer holds the backlog.
  // 5 ms: ~200 wake-ups/s, each costing ~30 us of CPU on a KVM guest with page-table isolation.
  int coalesce_us = 5000;
};

class UdpPacketStream final : public PacketStream {
 public:
  // Throws std::runtime_error with the address and the system error on failure.
  explicit UdpPacketStream(UdpOptions options);
  ~UdpPacketStream() override;
  UdpPacketStream(const UdpPacketStream&) = delete;
  UdpPacketStream& operator=(const UdpPacketStream&) = delete;

  PacketStatus next(Packet& packet, std::chrono::milliseconds timeout) override;

  // Datagrams the kernel dropped because the socket buffer was full (SO_RXQ_OVFL).
  std::uint64_t kernel_drops() const noexcept { return kernel_drops_; }
  int effective_receive_buffer() const noexcept { return rcvbuf_; }
  int port() const noexcept { return bound_port_; }  // the bound port (useful with port 0)

  // Before a coalescing wait: a CLOCK_MONOTONIC time [ns] before which no
  // frame can be complete (0 = unknown; DecodingFrameSource::frame_due_steady_ns).
  // The wait then lasts until that time instead of coalesce_us: packets in the
  // middle of a frame wait in the socket buffer, the frame's last one is still
  // received within coalesce_us. The hold is bounded to half of what the
  // socket buffer holds at the measured data rate.
  void set_hold(std::function<std::int64_t()> frame_due) { frame_due_ = std::move(frame_due); }
  // The longest hold the socket buffer allows now [us]; 0 until a rate is measured.
  std::int64_t max_hold_us() const noexcept { return max_hold_us_; }

 private:
  UdpOptions opt_;
  int fd_ = -1;
  int rcvbuf_ = 0;
  int bound_port_ = 0;
  std::vector<std::uint8_t> data_;     // batch * max_datagram
  std::vector<std::uint8_t> control_;  // cmsg space per message
  std::vector<unsigned char> hdrs_;    // mmsghdr array storage
  std::vector<unsigned char> iovs_;    // iovec array storage
  int count_ = 0, index_ = 0;
  int used_ = 0;  // headers the last recvmmsg filled (their control length to reset)
  bool last_batch_full_ = true;
  std::uint32_t last_ovfl_ = 0;
  std::uint64_t kernel_drops_ = 0;
  // The hold: the frame-due callback, and the data rate over the last 0.2 s or more.
  std::function<std::int64_t()> frame_due_;
  std::uint64_t rate_datagrams_ = 0, rate_bytes_ = 0;
  std::int64_t rate_since_ns_ = 0;
  std::int64_t max_hold_us_ = 0;
  void measure_rate(int datagrams, std::uint64_t bytes) noexcept;
  std::int64_t wait_us(std::chrono::milliseconds timeout) const noexcept;
};

}  // namespace rt
