#include "sim/capture_writer.hpp"

#include <array>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

namespace rt::sim {
namespace {
void le(std::vector<std::uint8_t>& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void be(std::vector<std::uint8_t>& b, std::uint64_t v, int n) {
  for (int i = n - 1; i >= 0; --i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
}  // namespace

PcapWriter::PcapWriter(const std::string& path) : f_(std::fopen(path.c_str(), "wb")) {
  if (f_ == nullptr) throw std::runtime_error(path + ": cannot create the capture file");
  std::vector<std::uint8_t> h;
  le(h, 0xA1B2C3D4U, 4);  // microsecond-resolution pcap
  le(h, 2, 2);
  le(h, 4, 2);
  le(h, 0, 4);            // thiszone
  le(h, 0, 4);            // sigfigs
  le(h, 65535, 4);        // snaplen
  le(h, 1, 4);            // LINKTYPE_ETHERNET
  std::fwrite(h.data(), 1, h.size(), f_);
}

PcapWriter::~PcapWriter() {
  if (f_ != nullptr) std::fclose(f_);
}

void PcapWriter::write_udp(const std::uint8_t* payload, std::size_t size, std::int64_t time_ns, std::uint16_t src_port,
                           std::uint16_t dst_port) {
  std::vector<std::uint8_t> b;
  b.reserve(64);
  const std::size_t ip_len = 20 + 8 + size;
  const std::size_t frame_len = 14 + ip_len;
  le(b, static_cast<std::uint64_t>(time_ns / 1000000000), 4);
  le(b, static_cast<std::uint64_t>((time_ns % 1000000000) / 1000), 4);
  le(b, frame_len, 4);
  le(b, frame_len, 4);
  // Ethernet: destination, source, IPv4.
  for (const int x : {0x02, 0x00, 0x00, 0x00, 0x00, 0x10}) b.push_back(static_cast<std::uint8_t>(x));
  for (const int x : {0xBC, 0x0F, 0xA7, 0x00, 0x00, 0x50}) b.push_back(static_cast<std::uint8_t>(x));
  be(b, 0x0800, 2);
  const std::size_t ip0 = b.size();
  b.push_back(0x45);
  b.push_back(0);
  be(b, ip_len, 2);
  be(b, ip_id_++, 2);
  be(b, 0x4000, 2);  // don't fragment (the capture holds reassembled datagrams)
  b.push_back(64);
  b.push_back(17);   // UDP
  be(b, 0, 2);       // checksum, filled below
  for (const int x : {192, 168, 1, 50}) b.push_back(static_cast<std::uint8_t>(x));
  for (const int x : {192, 168, 1, 10}) b.push_back(static_cast<std::uint8_t>(x));
  std::uint32_t sum = 0;
  for (std::size_t i = ip0; i < ip0 + 20; i += 2) sum += static_cast<std::uint32_t>(b[i] << 8 | b[i + 1]);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  const auto cks = static_cast<std::uint16_t>(~sum);
  b[ip0 + 10] = static_cast<std::uint8_t>(cks >> 8);
  b[ip0 + 11] = static_cast<std::uint8_t>(cks & 0xFF);
  be(b, src_port, 2);
  be(b, dst_port, 2);
  be(b, 8 + size, 2);
  be(b, 0, 2);  // no UDP checksum (allowed over IPv4)
  std::fwrite(b.data(), 1, b.size(), f_);
  std::fwrite(payload, 1, size, f_);
}

std::string ground_truth_line(const FrameRender& f) {
  nlohmann::ordered_json j;
  j["frame"] = f.frame_index;
  j["stamp"] = static_cast<double>(f.stamp_ns) * 1e-9;
  auto actors = nlohmann::ordered_json::array();
  for (const auto& a : f.truth) {
    nlohmann::ordered_json o;
    o["id"] = a.id;
    o["class"] = class_name(a.cls);
    o["x"] = a.x;
    o["y"] = a.y;
    o["z"] = a.z;
    o["l"] = a.l;
    o["w"] = a.w;
    o["h"] = a.h;
    o["yaw"] = a.yaw;
    o["vx"] = a.vx;
    o["vy"] = a.vy;
    o["hits"] = a.hits;
    actors.push_back(std::move(o));
  }
  j["actors"] = std::move(actors);
  return j.dump();
}

}  // namespace rt::sim
