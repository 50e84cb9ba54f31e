// roadside-sim SCENARIO.yaml OUTDIR: ray-casts a scenario into an Ouster
// capture (OUTDIR/capture.pcap, OUTDIR/metadata.json) and its ground truth
// (OUTDIR/ground_truth.jsonl). SCENARIO "builtin" is the embedded intersection.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "sim/capture_writer.hpp"
#include "sim/ouster_packets.hpp"
#include "sim/simulator.hpp"

namespace {
// The frame's returns in the base frame as a binary PCD (x y z intensity).
void write_pcd(const std::string& path, const rt::sim::FrameRender& f) {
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

int main(int argc, char** argv) {
  CLI::App app{"roadside-sim: scenario -> Ouster capture + ground truth"};
  std::string scenario_path, outdir;
  double duration = -1.0;
  app.add_option("scenario", scenario_path, "scenario YAML file, or 'builtin' for the embedded intersection")->required();
  app.add_option("outdir", outdir, "output folder (created)")->required();
  app.add_option("--duration", duration, "override the scenario duration [s]");
  std::vector<long long> pcd_frames;
  app.add_option("--pcd-frame", pcd_frames, "also write OUTDIR/frame_N.pcd: the returns of frame N in the base frame");
  CLI11_PARSE(app, argc, argv);
  try {
    rt::sim::Scenario sc = scenario_path == "builtin" ? rt::sim::default_scenario() : rt::sim::load_scenario(scenario_path);
    if (duration > 0) sc.duration_s = duration;
    std::filesystem::create_directories(outdir);
    const auto t0 = std::chrono::steady_clock::now();
    rt::sim::Simulator sim(sc);
    sim.set_keep_points(!pcd_frames.empty());
    const auto& sensor = sim.sensor();
    {
      std::ofstream meta(outdir + "/metadata.json");
      meta << rt::sim::metadata_json(sensor) << "\n";
      if (!meta) throw std::runtime_error(outdir + "/metadata.json: cannot write");
    }
    rt::sim::PcapWriter pcap(outdir + "/capture.pcap");
    std::ofstream gt(outdir + "/ground_truth.jsonl");
    if (!gt) throw std::runtime_error(outdir + "/ground_truth.jsonl: cannot write");
    rt::sim::FrameRender frame;
    rt::sim::PacketBatch batch;
    const auto port = static_cast<std::uint16_t>(sensor.udp_port_lidar);
    std::size_t packets = 0, returns = 0;
    double render_s = 0.0;
    const std::int64_t n = sim.frames_per_run();
    for (std::int64_t k = 0; k < n; ++k) {
      const auto r0 = std::chrono::steady_clock::now();
      sim.render(k, frame);
      render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
      rt::sim::encode_frame_packets(sensor, frame, batch);
      for (std::size_t i = 0; i < batch.count(); ++i) pcap.write_udp(batch.packet(i), batch.packet_size, batch.release_ns[i], port, port);
      packets += batch.count();
      for (const auto r : frame.range_mm) returns += r != 0 ? 1U : 0U;
      gt << rt::sim::ground_truth_line(frame) << "\n";
      if (std::find(pcd_frames.begin(), pcd_frames.end(), k) != pcd_frames.end()) write_pcd(outdir + "/frame_" + std::to_string(k) + ".pcd", frame);
    }
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("roadside-sim: %s (%s, %d x %d px window), %lld frames, %zu packets of %zu B, %.0f returns/frame\n",
                sc.name.c_str(), sensor.preset.c_str(), sensor.window_columns(), sensor.pixels_per_column,
                static_cast<long long>(n), packets, batch.packet_size, n > 0 ? static_cast<double>(returns) / static_cast<double>(n) : 0.0);
    std::printf("roadside-sim: ray casting %.2f ms/frame, total %.2f s for %.1f s of scenario -> %s\n",
                n > 0 ? 1e3 * render_s / static_cast<double>(n) : 0.0, total_s, sc.duration_s, outdir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roadside-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
