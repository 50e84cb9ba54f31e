// roadside-decode: a capture + the sensor's metadata or calibration -> one PCD
// file per assembled frame, for viewing a capture in any point-cloud viewer.
//
//   roadside-decode --family ouster --metadata os1.json --pcap drive.pcap --out frames/
//   roadside-decode --family velodyne --velodyne-model VLP16 --metadata VLP16db.yaml
//     --pcap vlp.pcap --port 2368 --out frames/ --mounting 5.9,180,20,0
#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>

#include "core/ingest_types.hpp"
#include "ingest/capture_export.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Decode a lidar capture into one PCD file per frame"};
  rt::SourceConfig src;
  src.type = rt::SourceType::kPcap;
  src.replay_speed = 0.0;
  src.port = -1;  // -1 = the family's default data port
  rt::ExportOptions ex;
  std::string family = "ouster", incomplete = "publish";
  std::vector<double> mounting;
  app.add_option("--pcap", src.pcap, "capture file (pcap or pcapng)")->required()->check(CLI::ExistingFile);
  app.add_option("--metadata", src.metadata, "Ouster metadata JSON, Velodyne calibration YAML or Hesai angle-correction CSV")
      ->required();
  app.add_option("--family", family, "sensor family")->check(CLI::IsMember({"ouster", "velodyne", "hesai"}));
  app.add_option("--out", ex.out_dir, "output folder")->required();
  app.add_option("--port", src.port, "UDP destination port to keep (0 = all; default 7502 Ouster, 2368 Velodyne/Hesai)");
  app.add_flag("--ros-azimuth", src.velodyne_ros_azimuth, "Velodyne: interpolate firing azimuths as the ROS driver / nebula do");
  app.add_option("--fov-min", src.fov_min_deg, "first azimuth kept [deg] (Velodyne/Hesai)");
  app.add_option("--fov-max", src.fov_max_deg, "last azimuth kept [deg] (Velodyne/Hesai)");
  app.add_option("--velodyne-model", src.velodyne_model, "VLP16, VLP32C, HDL32E, VLS128");
  app.add_option("--hesai-model", src.hesai_model,
                 "Pandar40P, Pandar64, PandarQT64, PandarQT128, PandarXT16, PandarXT32, PandarXT32M");
  app.add_option("--cut-azimuth", src.cut_azimuth_deg, "Velodyne/Hesai frame cut azimuth [deg]");
  app.add_option("--min-range", src.min_range_m, "drop returns nearer than this [m] (Velodyne/Hesai)");
  app.add_option("--max-range", src.max_range_m, "drop returns farther than this [m] (Velodyne/Hesai)");
  app.add_option("--incomplete", incomplete, "incomplete frames: publish or drop")->check(CLI::IsMember({"publish", "drop"}));
  app.add_option("--mounting", mounting, "height,roll,pitch,yaw [m, deg]: write base-frame points")->expected(4);
  app.add_option("--max-frames", ex.max_frames, "stop after this many frames (0 = all)");
  CLI11_PARSE(app, argc, argv);

  src.family = family == "ouster" ? rt::SensorFamily::kOuster
                                  : (family == "velodyne" ? rt::SensorFamily::kVelodyne : rt::SensorFamily::kHesai);
  if (src.port < 0) src.port = src.family == rt::SensorFamily::kOuster ? 7502 : 2368;
  src.incomplete_frames = incomplete == "drop" ? rt::IncompleteFrames::kDrop : rt::IncompleteFrames::kPublish;
  if (!mounting.empty()) {
    ex.mounting =
        rt::MountingConfig{.height = mounting[0], .roll_deg = mounting[1], .pitch_deg = mounting[2], .yaw_deg = mounting[3]};
  }
  try {
    const rt::ExportResult r = rt::export_frames_to_pcd(src, ex);
    std::printf("%s\nframes %zu (incomplete %zu), points %zu, packets %llu, refused %llu, lost %llu -> %s (%s frame)\n",
                r.description.c_str(), r.frames, r.incomplete, r.points, static_cast<unsigned long long>(r.packets),
                static_cast<unsigned long long>(r.refused), static_cast<unsigned long long>(r.dropped), ex.out_dir.c_str(),
                ex.mounting ? "base" : "sensor");
    return r.frames > 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roadside-decode: %s\n", e.what());
    return 1;
  }
}
