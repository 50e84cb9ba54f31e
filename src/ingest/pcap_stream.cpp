#include "ingest/pcap_stream.hpp"

#include <pcap/pcap.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <thread>

#include "ingest/clock.hpp"
#include "ingest/bytes.hpp"

namespace rt {
namespace {


// Link-layer header -> IP packet (offset and ethertype-like protocol: 4 or 6, 0 = other).
bool link_to_ip(int linktype, const std::uint8_t* f, std::size_t n, std::size_t& off, int& ipver) noexcept {
  std::uint16_t ethertype = 0;
  switch (linktype) {
    case DLT_EN10MB: {
      if (n < 14) return false;
      off = 14;
      ethertype = bytes::u16_be(f + 12);
      // Up to two VLAN tags (802.1Q / 802.1ad).
      for (int k = 0; k < 2 && (ethertype == 0x8100 || ethertype == 0x88A8); ++k) {
        if (n < off + 4) return false;
        ethertype = bytes::u16_be(f + off + 2);
        off += 4;
      }
      break;
    }
    case DLT_NULL:
    case DLT_LOOP: {
      if (n < 4) return false;
      // The address family in host (DLT_NULL) or network (DLT_LOOP) order: 2 = IPv4, 24/28/30 = IPv6.
      const std::uint32_t fam = linktype == DLT_LOOP ? bytes::u32_be(f) : (bytes::u32(f) < 256 ? bytes::u32(f) : bytes::u32_be(f));
      off = 4;
      ipver = fam == 2 ? 4 : ((fam == 24 || fam == 28 || fam == 30) ? 6 : 0);
      return ipver != 0;
    }
    case DLT_RAW:
    case 101:  // LINKTYPE_RAW
    case 228:  // LINKTYPE_IPV4
    case 229:  // LINKTYPE_IPV6
      off = 0;
      if (n < 1) return false;
      ipver = f[0] >> 4;
      return ipver == 4 || ipver == 6;
    case DLT_LINUX_SLL:
      if (n < 16) return false;
      off = 16;
      ethertype = bytes::u16_be(f + 14);
      break;
    case 276:  // DLT_LINUX_SLL2
      if (n < 20) return false;
      off = 20;
      ethertype = bytes::u16_be(f);
      break;
    default: return false;
  }
  ipver = ethertype == 0x0800 ? 4 : (ethertype == 0x86DD ? 6 : 0);
  return ipver != 0;
}

}  // namespace

bool extract_udp(int linktype, const std::uint8_t* f, std::size_t n, UdpView& out) noexcept {
  out = UdpView{};
  if (f == nullptr) return false;
  std::size_t off = 0;
  int ipver = 0;
  if (!link_to_ip(linktype, f, n, off, ipver)) return false;
  std::size_t udp = 0;
  if (ipver == 4) {
    if (n < off + 20 || (f[off] >> 4) != 4) return false;
    const std::size_t ihl = static_cast<std::size_t>(f[off] & 0x0F) * 4;
    if (ihl < 20 || n < off + ihl) return false;
    if (f[off + 9] != 17) return false;  // not UDP
    const std::uint16_t frag = bytes::u16_be(f + off + 6);
    if ((frag & 0x3FFF) != 0) {  // more-fragments flag or a fragment offset
      out.fragment = true;
      return false;
    }
    udp = off + ihl;
  } else {
    if (n < off + 40 || (f[off] >> 4) != 6) return false;
    if (f[off + 6] != 17) return false;  // extension headers are not followed
    udp = off + 40;
  }
  if (n < udp + 8) return false;
  const std::size_t ulen = bytes::u16_be(f + udp + 4);
  if (ulen < 8) return false;
  std::size_t plen = ulen - 8;
  // A snap length shorter than the datagram truncates it: not a whole packet.
  if (n < udp + 8 + plen) return false;
  out.payload = f + udp + 8;
  out.size = plen;
  out.dst_port = bytes::u16_be(f + udp + 2);
  return true;
}

struct PcapPacketStream::Impl {
  pcap_t* pcap = nullptr;
  FILE* mem = nullptr;
  int linktype = 0;
  ~Impl() { close(); }
  void close() {
    if (pcap) pcap_close(pcap);  // also closes `mem`
    pcap = nullptr;
    mem = nullptr;
  }
};

PcapPacketStream::PcapPacketStream(PcapReplayOptions options) : opt_(std::move(options)), impl_(std::make_unique<Impl>()) {
  open();
}

PcapPacketStream::PcapPacketStream(const std::uint8_t* data, std::size_t size) : impl_(std::make_unique<Impl>()) {
  opt_.speed = 0.0;
  char err[PCAP_ERRBUF_SIZE] = {};
  // fmemopen needs a non-empty buffer; an empty capture is simply at its end.
  if (size == 0) return;
  impl_->mem = fmemopen(const_cast<std::uint8_t*>(data), size, "rb");
  if (!impl_->mem) return;
  impl_->pcap = pcap_fopen_offline_with_tstamp_precision(impl_->mem, PCAP_TSTAMP_PRECISION_NANO, err);
  if (!impl_->pcap) {
    std::fclose(impl_->mem);
    impl_->mem = nullptr;
    return;
  }
  impl_->linktype = pcap_datalink(impl_->pcap);
}

PcapPacketStream::~PcapPacketStream() = default;

void PcapPacketStream::open() {
  impl_->close();
  char err[PCAP_ERRBUF_SIZE] = {};
  impl_->pcap = pcap_open_offline_with_tstamp_precision(opt_.path.c_str(), PCAP_TSTAMP_PRECISION_NANO, err);
  if (!impl_->pcap) throw std::runtime_error("capture " + opt_.path + ": " + err);
  impl_->linktype = pcap_datalink(impl_->pcap);
}

bool PcapPacketStream::read_next() noexcept {
  if (!impl_->pcap) return false;
  for (;;) {
    pcap_pkthdr* hdr = nullptr;
    const u_char* bytes = nullptr;
    // Where the record starts: libpcap reads the file through this stream.
    FILE* file = pcap_file(impl_->pcap);
    const long at = file != nullptr ? std::ftell(file) : -1L;
    const int rc = pcap_next_ex(impl_->pcap, &hdr, &bytes);
    if (rc == PCAP_ERROR && damaged_at_ < 0) {
      // A damaged record (cut off, or a header libpcap refuses): the capture
      // ends there; every record before it was delivered.
      damaged_at_ = at;
      damage_ = "byte " + (at >= 0 ? std::to_string(at) : std::string("?")) + " (record " + std::to_string(records_ + 1) +
                "): " + pcap_geterr(impl_->pcap);
    }
    if (rc != 1) return false;  // end of file or a damaged record: the capture ends there
    ++records_;
    UdpView v;
    if (!extract_udp(impl_->linktype, bytes, hdr->caplen, v)) {
      if (v.fragment) ++fragments_;
      continue;
    }
    if (opt_.port != 0 && v.dst_port != opt_.port) continue;
    // Never empty, so data() is valid even for an empty datagram.
    if (buf_.size() < std::max<std::size_t>(v.size, 1)) buf_.resize(std::max<std::size_t>(v.size, 65536));
    if (v.size > 0) std::memcpy(buf_.data(), v.payload, v.size);
    pending_size_ = v.size;
    pending_port_ = v.dst_port;
    // A damaged record's time may lie before 1970 or beyond what the record
    // clock holds: it is clamped to [1970, 2100), and the packet is still decoded.
    constexpr std::int64_t kMaxSec = 4102444800LL;  // 2100-01-01
    const std::int64_t sec = std::clamp<std::int64_t>(static_cast<std::int64_t>(hdr->ts.tv_sec), 0, kMaxSec - 1);
    const std::int64_t sub = std::clamp<std::int64_t>(static_cast<std::int64_t>(hdr->ts.tv_usec), 0, 999999999LL);
    pending_rec_ns_ = sec * 1000000000LL + sub;
    return true;
  }
}

PacketStatus PcapPacketStream::next(Packet& packet, std::chrono::milliseconds timeout) {
  if (!has_pending_) {
    if (!read_next()) {
      if (!opt_.loop || opt_.path.empty() || records_ == 0) return PacketStatus::kEnd;
      // Loop: the next pass continues the record clock after the last packet.
      loop_offset_ns_ += (last_rec_ns_ - first_rec_ns_) + 1000000;
      first_rec_ns_ = -1;
      pacing_started_ = false;
      open();
      if (!read_next()) return PacketStatus::kEnd;
    }
    has_pending_ = true;
    if (first_rec_ns_ < 0) first_rec_ns_ = pending_rec_ns_;
    last_rec_ns_ = pending_rec_ns_;
  }
  if (opt_.speed > 0.0) {
    const std::int64_t now = steady_ns();
    if (!pacing_started_) {
      pacing_started_ = true;
      wall_base_ns_ = now;
      rec_base_ns_ = pending_rec_ns_;
    }
    const auto due = wall_base_ns_ + static_cast<std::int64_t>(static_cast<double>(pending_rec_ns_ - rec_base_ns_) / opt_.speed);
    if (due > now) {
      const std::int64_t wait = std::min<std::int64_t>(due - now, std::chrono::nanoseconds(timeout).count());
      if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
      if (steady_ns() < due) return PacketStatus::kTimeout;
    }
  }
  has_pending_ = false;
  packet.data = buf_.data();
  packet.size = pending_size_;
  packet.dst_port = pending_port_;
  packet.host_time_ns = pending_rec_ns_ + loop_offset_ns_;
  return PacketStatus::kPacket;
}

}  // namespace rt
