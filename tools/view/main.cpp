// roadside-view: one frame of a recording from above as PNG (points from an
// optional PCD file, track boxes with ids and velocity arrows, optional truth),
// or with --html a self-contained animated page of the whole recording; with
// --traffic, the traffic stage's zones, counts and events over both.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <yaml-cpp/yaml.h>

#include "config/config_loader.hpp"
#include "core/mounting.hpp"
#include "eval/plots.hpp"
#include "eval/recording_page.hpp"
#include "pcd_points.hpp"

namespace {
// tracking.lanes of a YAML file (a configuration or a learned-lanes file).
std::vector<rt::eval::LaneView> read_lanes(const std::string& path) {
  const YAML::Node root = YAML::LoadFile(path);
  const YAML::Node lanes = root["tracking"] ? root["tracking"]["lanes"] : YAML::Node();
  if (!lanes || !lanes.IsSequence()) throw std::runtime_error(path + ": no tracking.lanes list");
  std::vector<rt::eval::LaneView> out;
  for (const auto& l : lanes) {
    rt::eval::LaneView v;
    v.heading = l["heading_deg"].as<double>() * 3.14159265358979323846 / 180.0;
    for (const auto& p : l["vertices"]) v.vertices.push_back({p[0].as<double>(), p[1].as<double>()});
    out.push_back(std::move(v));
  }
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roadside-view: draw a recording of object lists from above"};
  std::string tracks_path, truth_path, pcd_path, png_path, html_path;
  long long frame_no = -1;
  bool pcd_in_sensor_frame = false;
  app.add_option("--tracks", tracks_path, "JSON-lines recording of the daemon")->required();
  app.add_option("--truth", truth_path, "ground_truth.jsonl (optional)");
  app.add_option("--frame", frame_no, "frame number to draw (default: the one with most objects)");
  app.add_option("--pcd", pcd_path, "points to draw (PCD, base frame unless --pcd-sensor-frame)");
  app.add_flag("--pcd-sensor-frame", pcd_in_sensor_frame, "the PCD is in the sensor frame: apply the paper's mounting");
  app.add_option("-o,--png", png_path, "PNG to write");
  app.add_option("--html", html_path, "write a self-contained animated page of the whole recording");
  std::string lanes_path;
  app.add_option("--lanes", lanes_path,
                 "lanes to draw under the frame: a configuration or a learned-lanes file (its tracking.lanes)");
  std::string traffic_path;
  app.add_option("--traffic", traffic_path,
                 "draw the traffic stage's zones, counts and events: a configuration with a traffic section (docs/traffic.md)");
  CLI11_PARSE(app, argc, argv);
  try {
    if (png_path.empty() && html_path.empty()) throw std::runtime_error("give -o out.png and/or --html out.html");
    const auto tracks = rt::eval::read_tracks_jsonl(tracks_path);
    if (tracks.empty()) throw std::runtime_error(tracks_path + ": no frames");
    std::vector<rt::eval::TruthFrame> truth;
    if (!truth_path.empty()) truth = rt::eval::read_truth_jsonl(truth_path);
    rt::eval::TrafficTimeline traffic;
    if (!traffic_path.empty()) {
      const rt::TrafficConfig tc = rt::load_config(traffic_path).traffic;
      if (!tc.enabled()) throw std::runtime_error(traffic_path + ": key 'traffic': expected lines or zones, got none");
      traffic = rt::eval::traffic_timeline(tc, tracks, rt::eval::EvalOptions{});
    }
    const rt::eval::TrafficTimeline* tl = traffic_path.empty() ? nullptr : &traffic;
    if (!html_path.empty()) {
      std::ofstream out(html_path);
      out << rt::eval::recording_html(tracks, truth, "roadside-view: " + tracks_path, tl);
      if (!out) throw std::runtime_error(html_path + ": cannot write");
      std::printf("wrote %s (%zu frames)\n", html_path.c_str(), tracks.size());
    }
    if (!png_path.empty()) {
      std::size_t k = 0;
      if (frame_no >= 0) {
        while (k < tracks.size() && tracks[k].frame != frame_no) ++k;
        if (k == tracks.size()) throw std::runtime_error("frame " + std::to_string(frame_no) + " is not in " + tracks_path);
      } else {
        for (std::size_t i = 0; i < tracks.size(); ++i)
          if (tracks[i].objects.size() > tracks[k].objects.size()) k = i;
      }
      rt::eval::FrameView v;
      v.tracks = &tracks[k];
      const rt::eval::TruthFrame* best = nullptr;
      for (const auto& g : truth)
        if (best == nullptr || std::abs(g.stamp - tracks[k].stamp) < std::abs(best->stamp - tracks[k].stamp)) best = &g;
      if (best != nullptr && std::abs(best->stamp - tracks[k].stamp) < 0.05) v.truth = best;
      if (!pcd_path.empty()) {
        v.points = rt::view::read_pcd_xyz(pcd_path);
        if (pcd_in_sensor_frame) {
          const auto tf = rt::sensor_to_base(rt::MountingConfig{});
          for (std::size_t i = 0; i + 2 < v.points.size(); i += 3) {
            const auto p = tf.apply(v.points[i], v.points[i + 1], v.points[i + 2]);
            for (std::size_t q = 0; q < 3; ++q) v.points[i + q] = static_cast<float>(p[q]);
          }
        }
      }
      if (!lanes_path.empty()) v.lanes = read_lanes(lanes_path);
      v.traffic = tl;
      v.traffic_frame = k;
      v.stamp = tracks[k].stamp;
      char title[160];
      std::snprintf(title, sizeof title, "frame %lld, stamp %.3f s, %zu tracks", static_cast<long long>(tracks[k].frame),
                    tracks[k].stamp, tracks[k].objects.size());
      v.title = title;
      rt::eval::draw_frame_png(png_path, v);
      std::printf("wrote %s (%s)\n", png_path.c_str(), title);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roadside-view: %s\n", e.what());
    return 1;
  }
  return 0;
}
