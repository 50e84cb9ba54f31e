// roadside-calibrate: levels the sensor from the ground it sees. Reads a
// capture, a PCD folder or the live sensor (the daemon's frame sources), fits
// the ground over many frames and prints a config fragment: the mounting's
// height, roll and pitch (yaw kept: the ground does not show it) and, as
// comments, how flat the result is (the ground residual, per-sector residuals
// and the spread of the per-frame fits).
//
//   roadside-calibrate --family ouster --metadata os1.json --pcap site.pcap
//   roadside-calibrate --config /etc/roadside/site.yaml --seconds 20   # the configured source (live)
//   roadside-calibrate --pcd-folder frames/ --roll-hint 180 -o mounting.yaml
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "app/cli.hpp"
#include "calibrate/level_source.hpp"
#include "config/config_loader.hpp"
#include "ingest/frame_source_factory.hpp"

int main(int argc, char** argv) {
  CLI::App app{"roadside-calibrate: the mounting's height, roll and pitch from the ground"};
  rt::app::ConfigArgs config_args;
  std::string pcap, pcd_folder, metadata, family, velodyne_model, hesai_model, out_path;
  int udp_port = -1, port = -1;
  std::string bind_address;
  double seconds = 10.0, min_range = -1, max_range = -1, cut_azimuth = -1;
  std::optional<double> roll_hint, yaw;
  bool no_hint = false, ros_azimuth = false;
  std::size_t max_frames = 0;
  rt::calibrate::GroundFitOptions fit;
  rt::app::add_config_option(
      app, config_args, "daemon configuration: its source is read, its mounting's roll is the 0/180 hint and its yaw is kept");
  rt::app::add_set_option(app, config_args);
  app.add_option("--pcap", pcap, "capture file (pcap or pcapng)");
  app.add_option("--pcd-folder", pcd_folder, "folder of PCD files in the sensor frame");
  app.add_option("--udp", udp_port, "read the live sensor on this UDP port");
  app.add_option("--bind", bind_address, "local IPv4 address for --udp");
  app.add_option("--metadata", metadata, "Ouster metadata JSON, Velodyne calibration YAML or Hesai angle-correction CSV");
  app.add_option("--family", family, "sensor family")->check(CLI::IsMember({"ouster", "velodyne", "hesai"}));
  app.add_option("--port", port, "capture: UDP destination port to keep (0 = all; default the family's)");
  app.add_option("--velodyne-model", velodyne_model, "VLP16, VLP32C, HDL32E, VLS128");
  app.add_option("--hesai-model", hesai_model,
                 "Pandar40P, Pandar64, PandarQT64, PandarQT128, PandarXT16, PandarXT32, PandarXT32M");
  app.add_option("--min-range", min_range, "decoder: drop returns nearer than this [m] (Velodyne/Hesai)");
  app.add_option("--max-range", max_range, "decoder: drop returns farther than this [m] (Velodyne/Hesai)");
  app.add_option("--cut-azimuth", cut_azimuth, "decoder: frame cut azimuth [deg] (Velodyne/Hesai)");
  app.add_flag("--ros-azimuth", ros_azimuth, "Velodyne: firing azimuths as the ROS driver / nebula compute them");
  app.add_option("--seconds", seconds, "live sensor or simulator: fit over this many seconds of frames")->capture_default_str();
  app.add_option("--max-frames", max_frames, "stop after this many frames (0 = all of a capture)");
  app.add_option("--roll-hint", roll_hint,
                 "configured roll [deg]: |roll| < 90 = sensor upright, else upside down (ground vs ceiling)");
  app.add_flag("--no-hint", no_hint, "ignore the configured roll: take the best-supported plane below the sensor");
  app.add_option("--yaw", yaw, "yaw to print [deg] (not observable from the ground; default the configured one)");
  app.add_option("--fit-min-range", fit.min_range_m, "returns nearer are not fitted [m]")->capture_default_str();
  app.add_option("--fit-max-range", fit.max_range_m, "returns farther are not fitted [m]")->capture_default_str();
  app.add_option("--band", fit.inlier_band_m, "inlier band of the robust fit [m]")->capture_default_str();
  app.add_option("--sectors", fit.azimuth_sectors, "azimuth sectors of the residual report")->capture_default_str();
  app.add_option("--range-edges", fit.range_edges_m, "distance bands of the residual report [m]");
  app.add_option("-o,--out", out_path, "write the fragment here as well as to stdout");
  CLI11_PARSE(app, argc, argv);
  try {
    const bool from_config = !config_args.path.empty() || !config_args.overrides.empty();
    rt::DaemonConfig cfg = rt::load_config(config_args.path, config_args.overrides);
    rt::SourceConfig& src = cfg.source;
    if (!from_config) src = rt::SourceConfig{};
    if (!pcap.empty()) {
      src.type = rt::SourceType::kPcap;
      src.pcap = pcap;
    } else if (!pcd_folder.empty()) {
      src.type = rt::SourceType::kPcd;
      src.pcd_folder = pcd_folder;
    } else if (udp_port >= 0) {
      src.type = rt::SourceType::kUdp;
      src.port = udp_port;
    } else if (!from_config) {
      throw std::runtime_error("nothing to read: give --pcap, --pcd-folder, --udp or --config");
    }
    if (!family.empty()) {
      src.family = family == "ouster" ? rt::SensorFamily::kOuster
                                      : (family == "velodyne" ? rt::SensorFamily::kVelodyne : rt::SensorFamily::kHesai);
    }
    if (!metadata.empty()) src.metadata = metadata;
    if (!bind_address.empty()) src.bind_address = bind_address;
    if (!velodyne_model.empty()) src.velodyne_model = velodyne_model;
    if (!hesai_model.empty()) src.hesai_model = hesai_model;
    if (min_range >= 0) src.min_range_m = min_range;
    if (max_range >= 0) src.max_range_m = max_range;
    if (cut_azimuth >= 0) src.cut_azimuth_deg = cut_azimuth;
    if (ros_azimuth) src.velodyne_ros_azimuth = true;
    if (src.type == rt::SourceType::kPcap) {
      if (port >= 0) src.port = port;
      else if (!from_config) src.port = src.family == rt::SensorFamily::kOuster ? 7502 : 2368;
    }
    const bool live = src.type == rt::SourceType::kUdp || src.type == rt::SourceType::kSimulated;
    src.replay_speed = 0.0;
    src.pcd_rate_hz = 0.0;
    src.loop = false;
    src.incomplete_frames = rt::IncompleteFrames::kPublish;  // a partial frame still shows ground

    if (!no_hint) {
      if (roll_hint) fit.roll_hint_deg = roll_hint;
      else if (from_config) fit.roll_hint_deg = cfg.mounting.roll_deg;
    }
    fit.yaw_deg = yaw ? *yaw : cfg.mounting.yaw_deg;

    auto source = rt::make_frame_source(src);
    const std::string what = source->describe();
    const auto r = rt::calibrate::level_source(
        *source, fit,
        {.sensor_seconds = live ? seconds : 0.0, .wall_seconds = live ? 2 * seconds + 5 : 0.0, .max_frames = max_frames});
    char hint[64] = "no roll hint";
    if (fit.roll_hint_deg) std::snprintf(hint, sizeof hint, "roll hint %.1f deg", *fit.roll_hint_deg);
    const std::string text = rt::calibrate::level_report_yaml(r, what + " (" + std::string(hint) + ")", fit);
    std::cout << text;
    if (!out_path.empty()) {
      std::ofstream out(out_path);
      out << text;
      if (!out) throw std::runtime_error(out_path + ": cannot write");
    }
    if (!r.ok) {
      std::fprintf(stderr, "roadside-calibrate: not levelled: %s\n", r.reason.c_str());
      return 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roadside-calibrate: %s\n", e.what());
    return 1;
  }
  return 0;
}
