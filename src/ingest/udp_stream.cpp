#include "ingest/udp_stream.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <thread>

#include "ingest/clock.hpp"

namespace rt {
namespace {

[[noreturn]] void sys_fail(const std::string& what) {
  throw std::runtime_error("UDP source: " + what + ": " + std::strerror(errno));
}


constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64;

}  // namespace

UdpPacketStream::UdpPacketStream(UdpOptions options) : opt_(std::move(options)) {
  if (opt_.batch < 1) opt_.batch = 1;
  const std::string where = opt_.bind_address + ":" + std::to_string(opt_.port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) sys_fail("socket()");
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (opt_.receive_buffer_bytes > 0) {
    // SO_RCVBUFFORCE passes rmem_max when privileged; otherwise the capped request.
    if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &opt_.receive_buffer_bytes, sizeof(int)) != 0) {
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &opt_.receive_buffer_bytes, sizeof(int));
    }
  }
  socklen_t len = sizeof rcvbuf_;
  ::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_, &len);
  ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  ::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);

  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(opt_.port));
  const std::string bind_ip = opt_.multicast_group.empty() ? opt_.bind_address : std::string("0.0.0.0");
  if (::inet_pton(AF_INET, bind_ip.c_str(), &addr.sin_addr) != 1) {
    ::close(fd_);
    throw std::runtime_error("UDP source: bind address '" + opt_.bind_address + "' is not an IPv4 address");
  }
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    ::close(fd_);
    errno = e;
    sys_fail("bind " + where);
  }
  sockaddr_in bound{};
  socklen_t blen = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &blen);
  bound_port_ = ntohs(bound.sin_port);
  if (!opt_.multicast_group.empty()) {
    ip_mreq mreq{};
    if (::inet_pton(AF_INET, opt_.multicast_group.c_str(), &mreq.imr_multiaddr) != 1) {
      ::close(fd_);
      throw std::runtime_error("UDP source: multicast group '" + opt_.multicast_group + "' is not an IPv4 address");
    }
    ::inet_pton(AF_INET, opt_.bind_address.c_str(), &mreq.imr_interface);
    if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
      const int e = errno;
      ::close(fd_);
      errno = e;
      sys_fail("join multicast group " + opt_.multicast_group);
    }
  }
  const auto b = static_cast<std::size_t>(opt_.batch);
  data_.resize(b * opt_.max_datagram);
  control_.resize(b * kControlBytes);
  hdrs_.resize(b * sizeof(mmsghdr));
  iovs_.resize(b * sizeof(iovec));
  auto* hdrs = reinterpret_cast<mmsghdr*>(hdrs_.data());
  auto* iovs = reinterpret_cast<iovec*>(iovs_.data());
  for (std::size_t k = 0; k < b; ++k) {
    iovs[k].iov_base = data_.data() + k * opt_.max_datagram;
    iovs[k].iov_len = opt_.max_datagram;
    std::memset(&hdrs[k], 0, sizeof(mmsghdr));
    hdrs[k].msg_hdr.msg_iov = &iovs[k];
    hdrs[k].msg_hdr.msg_iovlen = 1;
    hdrs[k].msg_hdr.msg_control = control_.data() + k * kControlBytes;
    hdrs[k].msg_hdr.msg_controllen = kControlBytes;
  }
}

// Buffer use per datagram, for the hold's bound: the kernel charges a
// datagram's allocation (sk_buff, data rounded up, fragments) against the
// receive buffer, not its payload; twice the payload plus 1 KiB covers
// loopback and common NIC drivers.
void UdpPacketStream::measure_rate(int datagrams, std::uint64_t bytes) noexcept {
  rate_datagrams_ += static_cast<std::uint64_t>(datagrams);
  rate_bytes_ += bytes;
  const std::int64_t now = steady_ns();
  if (rate_since_ns_ == 0) {
    rate_since_ns_ = now;
    rate_datagrams_ = rate_bytes_ = 0;
    return;
  }
  const std::int64_t dt = now - rate_since_ns_;
  if (dt < 200000000LL) return;  // 0.2 s: two frames of a 10 Hz sensor
  const double charge_per_s =
      (2.0 * static_cast<double>(rate_bytes_) + 1024.0 * static_cast<double>(rate_datagrams_)) * 1e9 / static_cast<double>(dt);
  max_hold_us_ = charge_per_s > 0 ? static_cast<std::int64_t>(0.5 * rcvbuf_ / charge_per_s * 1e6) : 0;
  rate_since_ns_ = now;
  rate_datagrams_ = rate_bytes_ = 0;
}

// The wait before the next receive after a partial batch [us].
std::int64_t UdpPacketStream::wait_us(std::chrono::milliseconds timeout) const noexcept {
  std::int64_t wait = opt_.coalesce_us;
  if (frame_due_ && max_hold_us_ > wait) {
    if (const std::int64_t due = frame_due_(); due > 0) {
      wait = std::max(wait, std::min((due - steady_ns()) / 1000, max_hold_us_));
    }
  }
  return std::min<std::int64_t>(wait, std::chrono::microseconds(timeout).count());
}

UdpPacketStream::~UdpPacketStream() {
  if (fd_ >= 0) ::close(fd_);
}

PacketStatus UdpPacketStream::next(Packet& packet, std::chrono::milliseconds timeout) {
  auto* hdrs = reinterpret_cast<mmsghdr*>(hdrs_.data());
  if (index_ >= count_) {
    index_ = count_ = 0;
    if (!last_batch_full_ && opt_.coalesce_us > 0) {
      const std::int64_t wait = wait_us(timeout);
      if (wait > 0) std::this_thread::sleep_for(std::chrono::microseconds(wait));
    }
    // The headers are set up once; the kernel rewrites only the control
    // length (and msg_len / flags) of the entries a call filled.
    for (int i = 0; i < used_; ++i) hdrs[static_cast<std::size_t>(i)].msg_hdr.msg_controllen = kControlBytes;
    used_ = 0;
    // After a coalescing wait the datagrams are usually there: try first, poll only when none is.
    int n = ::recvmmsg(fd_, hdrs, static_cast<unsigned>(opt_.batch), MSG_DONTWAIT, nullptr);
    if (n <= 0) {
      pollfd pfd{fd_, POLLIN, 0};
      const int pr = ::poll(&pfd, 1, static_cast<int>(timeout.count()));
      if (pr <= 0) return PacketStatus::kTimeout;
      n = ::recvmmsg(fd_, hdrs, static_cast<unsigned>(opt_.batch), MSG_DONTWAIT, nullptr);
    }
    if (n <= 0) return PacketStatus::kTimeout;
    used_ = n;
    count_ = n;
    last_batch_full_ = n == opt_.batch;
    if (frame_due_) {
      std::uint64_t bytes = 0;
      for (int i = 0; i < n; ++i) bytes += hdrs[static_cast<std::size_t>(i)].msg_len;
      measure_rate(n, bytes);
    }
  }
  const auto k = static_cast<std::size_t>(index_++);
  msghdr& mh = hdrs[k].msg_hdr;
  std::int64_t stamp = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&mh); c != nullptr; c = CMSG_NXTHDR(&mh, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      stamp = static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
    } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t ovfl = 0;
      std::memcpy(&ovfl, CMSG_DATA(c), sizeof ovfl);
      // The kernel reports a running total of drops on this socket.
      if (ovfl > last_ovfl_) kernel_drops_ += ovfl - last_ovfl_;
      last_ovfl_ = ovfl;
    }
  }
  packet.data = data_.data() + k * opt_.max_datagram;
  packet.size = hdrs[k].msg_len;
  packet.host_time_ns = stamp != 0 ? stamp : realtime_ns();
  packet.dst_port = static_cast<std::uint16_t>(bound_port_);
  return PacketStatus::kPacket;
}

}  // namespace rt
