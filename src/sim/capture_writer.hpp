// Writes what roadside-sim produces: a classic libpcap capture (microsecond
// stamps, LINKTYPE_ETHERNET, Ethernet/IPv4/UDP to the sensor's lidar port) and
// the ground-truth JSON lines.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/simulator.hpp"

namespace rt::sim {

class PcapWriter {
 public:
  // Throws std::runtime_error when the file cannot be created.
  explicit PcapWriter(const std::string& path);
  ~PcapWriter();
  PcapWriter(const PcapWriter&) = delete;
  PcapWriter& operator=(const PcapWriter&) = delete;
  // One UDP datagram from the sensor (192.168.1.50:src_port) to the host (192.168.1.10:dst_port).
  void write_udp(const std::uint8_t* payload, std::size_t size, std::int64_t time_ns, std::uint16_t src_port,
                 std::uint16_t dst_port);

 private:
  std::FILE* f_ = nullptr;
  std::uint16_t ip_id_ = 0;
};

struct CaptureStats {
  std::int64_t frames = 0;
  std::size_t packets = 0, packet_size = 0;
  double returns_per_frame = 0;
  double render_ms_per_frame = 0;  // ray casting only [ms]
  double total_s = 0;              // everything, with the files [s]
};

// What roadside-sim does: OUTDIR/capture.pcap, the sensor file
// (OUTDIR/metadata.json for an Ouster, calibration.yaml for a Velodyne,
// angle_correction.csv for a Hesai: sensor_file_name()),
// OUTDIR/ground_truth.jsonl (created), plus OUTDIR/frame_N.pcd (the returns of
// frame N in the base frame) for each N in pcd_frames. Throws std::runtime_error.
CaptureStats write_capture(const Scenario& scenario, const std::string& outdir, const std::vector<std::int64_t>& pcd_frames = {});

// One ground-truth line (no trailing newline):
// {"frame": n, "stamp": t_s, "actors": [{"id","class","x","y","z","l","w","h","yaw","vx","vy","hits"}]}
std::string ground_truth_line(const FrameRender& f);

}  // namespace rt::sim
