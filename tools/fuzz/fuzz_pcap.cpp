// The pcap path: any bytes as a pcap/pcapng file through libpcap and our
// link-layer/IP/UDP parsing, the payloads into the Velodyne decoder; also the
// link-layer parser alone on the raw bytes for every link type we handle.
//
// Kept across inputs: one VLP-16 decoder, restarted before each input (two
// frame buffers of 140,800 points x 22 B at most: 6.2 MB) and its
// calibration. Under 10 MB: far under half of the 1 GB limit.
#include "fuzz_common.hpp"
#include "ingest/pcap_stream.hpp"
#include "ingest/velodyne_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (int linktype : {0, 1, 12, 14, 101, 108, 113, 228, 229, 276}) {
    rt::UdpView v;
    if (rt::extract_udp(linktype, data, size, v)) {
      if (v.payload < data || v.payload + v.size > data + size) std::abort();
    }
  }
  static const rt::VelodyneCalibration cal = [] {
    rt::VelodyneCalibration c;
    c.origin = "fuzz";
    c.lasers.resize(16);
    for (int i = 0; i < 16; ++i) c.lasers[static_cast<std::size_t>(i)].vert_correction = 0.02 * i - 0.26;
    return c;
  }();
  static rt::VelodyneDecoder d(rt::VelodyneModel::kVLP16, cal);
  d.restart(rt::SpinOptions{});
  rt::PcapPacketStream s(data, size);
  rt::Packet p;
  rt::Frame f;
  for (int n = 0; n < 10000 && s.next(p, std::chrono::milliseconds(0)) == rt::PacketStatus::kPacket; ++n) {
    (void)d.feed(p.data, p.size, p.host_time_ns);
    while (d.pop_frame(f)) rt::fuzz::check_frame(f, d.max_points_per_frame());
  }
  d.flush();
  while (d.pop_frame(f)) rt::fuzz::check_frame(f, d.max_points_per_frame());
  return 0;
}
