#include "sim/capture_writer.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "sim/ouster_packets.hpp"

namespace rt::sim {
namespace {
void le(std::vector<std::uint8_t>& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void be(std::vector<std::uint8_t>& b, std::uint64_t v, int n) {
  for (int i = n - 1; i >= 0; --i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
// The frame's returns in the base frame as a binary PCD (x y z intensity).
void write_pcd(const std::string& path, const FrameRender& f) {
  std::vector<float> pts;
  for (std::size_t i = 0; i < f.range_mm.size(); ++i) {
    if (f.range_mm[i] == 0) continue;
    for (std::size_t q = 0; q < 3; ++q) pts.push_back(static_cast<float>(f.point_base[i * 3 + q]));
    pts.push_back(static_cast<float>(f.reflectivity[i]));
  }
  std::ofstream out(path, std::ios::binary);
  const std::size_t n = pts.size() / 4;
  out << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " << n
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  out.write(reinterpret_cast<const char*>(pts.data()), static_cast<std::streamsize>(pts.size() * sizeof(float)));
  if (!out) throw std::runtime_error(path + ": cannot write");
}
}  // namespace

CaptureStats write_capture(const Scenario& scenario, const std::string& outdir, const std::vector<std::int64_t>& pcd_frames) {
  CaptureStats st;
  const auto t0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(outdir);
  Simulator sim(scenario);
  sim.set_keep_points(!pcd_frames.empty());
  const auto& sensor = sim.sensor();
  {
    const std::string path = outdir + "/" + sensor_file_name(sensor);
    std::ofstream meta(path);
    meta << sensor_file_text(sensor);
    if (sensor.family == Family::kOuster) meta << "\n";
    if (!meta) throw std::runtime_error(path + ": cannot write");
  }
  PcapWriter pcap(outdir + "/capture.pcap");
  std::ofstream gt(outdir + "/ground_truth.jsonl");
  if (!gt) throw std::runtime_error(outdir + "/ground_truth.jsonl: cannot write");
  FrameRender frame;
  PacketBatch batch;
  const auto port = static_cast<std::uint16_t>(sensor.udp_port_lidar);
  std::size_t returns = 0;
  double render_s = 0.0;
  st.frames = sim.frames_per_run();
  for (std::int64_t k = 0; k < st.frames; ++k) {
    const auto r0 = std::chrono::steady_clock::now();
    sim.render(k, frame);
    render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    encode_frame_packets(sensor, frame, batch);
    for (std::size_t i = 0; i < batch.count(); ++i)
      pcap.write_udp(batch.packet(i), batch.packet_size, batch.release_ns[i], port, port);
    st.packets += batch.count();
    for (const auto r : frame.range_mm) returns += r != 0 ? 1U : 0U;
    gt << ground_truth_line(frame) << "\n";
    if (std::find(pcd_frames.begin(), pcd_frames.end(), k) != pcd_frames.end())
      write_pcd(outdir + "/frame_" + std::to_string(k) + ".pcd", frame);
  }
  if (!gt) throw std::runtime_error(outdir + "/ground_truth.jsonl: cannot write");
  const auto n = static_cast<double>(std::max<std::int64_t>(1, st.frames));
  st.packet_size = batch.packet_size;
  st.returns_per_frame = static_cast<double>(returns) / n;
  st.render_ms_per_frame = 1e3 * render_s / n;
  st.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

PcapWriter::PcapWriter(const std::string& path) : f_(std::fopen(path.c_str(), "wb")) {
  if (f_ == nullptr) throw std::runtime_error(path + ": cannot create the capture file");
  std::vector<std::uint8_t> h;
  le(h, 0xA1B2C3D4U, 4);  // microsecond-resolution pcap
  le(h, 2, 2);
  le(h, 4, 2);
  le(h, 0, 4);      // thiszone
  le(h, 0, 4);      // sigfigs
  le(h, 65535, 4);  // snaplen
  le(h, 1, 4);      // LINKTYPE_ETHERNET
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
  b.push_back(17);  // UDP
  be(b, 0, 2);      // checksum, filled below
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
