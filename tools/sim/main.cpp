// roadside-sim SCENARIO.yaml OUTDIR: ray-casts a scenario into a capture of
// its sensor (OUTDIR/capture.pcap; Ouster OUTDIR/metadata.json, Velodyne
// OUTDIR/calibration.yaml, Hesai OUTDIR/angle_correction.csv) and its ground truth
// (OUTDIR/ground_truth.jsonl). SCENARIO "builtin" is the embedded intersection.
// roadside-sim --check SCENARIO.yaml: loads it (keys, sensor, overlapping
// actors) and exits 0, or 1 with the loader's message; writes nothing.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <stdexcept>

#include "sim/capture_writer.hpp"
#include "sim/simulator.hpp"

int main(int argc, char** argv) {
  CLI::App app{"roadside-sim: scenario -> sensor capture + ground truth"};
  std::string scenario_path, outdir;
  double duration = -1.0;
  bool check_only = false;
  std::vector<std::int64_t> pcd_frames;
  app.add_option("scenario", scenario_path, "scenario YAML file, or 'builtin' for the embedded intersection")->required();
  app.add_option("outdir", outdir, "output folder (created); not with --check");
  app.add_flag("--check", check_only, "only load the scenario (keys, sensor, overlaps): exit 0 when it loads, 1 with the reason");
  app.add_option("--duration", duration, "override the scenario duration [s]");
  app.add_option("--pcd-frame", pcd_frames, "also write OUTDIR/frame_N.pcd: the returns of frame N in the base frame");
  CLI11_PARSE(app, argc, argv);
  try {
    rt::sim::Scenario sc = scenario_path == "builtin" ? rt::sim::default_scenario() : rt::sim::load_scenario(scenario_path);
    if (check_only) {
      std::printf("roadside-sim: %s loads (%zu actors)\n", sc.name.c_str(), sc.actors.size());
      return 0;
    }
    if (outdir.empty()) throw std::runtime_error("an OUTDIR is needed (or --check)");
    if (duration > 0) sc.duration_s = duration;
    const auto sensor = rt::sim::make_sensor_model(sc.sensor);
    const auto st = rt::sim::write_capture(sc, outdir, pcd_frames);
    std::printf("roadside-sim: %s (%s, %d x %d px window), %lld frames, %zu packets of %zu B, %.0f returns/frame\n",
                sc.name.c_str(), sensor.preset.c_str(), sensor.window_columns(), sensor.pixels_per_column,
                static_cast<long long>(st.frames), st.packets, st.packet_size, st.returns_per_frame);
    std::printf("roadside-sim: ray casting %.2f ms/frame, total %.2f s for %.1f s of scenario -> %s\n", st.render_ms_per_frame,
                st.total_s, sc.duration_s, outdir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roadside-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
