// roadside-eval --tracks T.jsonl --truth G.jsonl [--json out.json] [--plots DIR]:
// scores a recording of the daemon's object lists against ground truth.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "eval/metrics.hpp"
#include "config/config_loader.hpp"
#include "eval/plots.hpp"
#include "eval/traffic_eval.hpp"

int main(int argc, char** argv) {
  CLI::App app{"roadside-eval: CLEAR-MOT, HOTA, errors, classes, existence and latency of a recording"};
  std::string tracks_path, truth_path, json_path, plots_dir;
  rt::eval::EvalOptions opt;
  app.add_option("--tracks", tracks_path, "the daemon's JSON-lines recording")->required();
  app.add_option("--truth", truth_path, "ground_truth.jsonl from roadside-sim")->required();
  app.add_option("--json", json_path, "write the figures as JSON here");
  app.add_option("--plots", plots_dir, "write PNG plots into this folder");
  std::string traffic_config, traffic_json;
  app.add_option("--traffic", traffic_config,
                 "also score the traffic measures: a config file whose traffic section gives the zones (docs/traffic.md)");
  app.add_option("--traffic-json", traffic_json, "write the traffic figures as JSON here");
  app.add_option("--gate", opt.gate_m, "centre-distance gate [m]")->capture_default_str();
  app.add_option("--min-hits", opt.min_hits, "truth with fewer lidar returns is ignored")->capture_default_str();
  app.add_option("--overlap-min-range", opt.overlap_min_range_m,
                 "vehicle box overlap: nearest distance from the sensor's foot [m]")
      ->capture_default_str();
  app.add_option("--overlap-max-range", opt.overlap_max_range_m, "vehicle box overlap: farthest distance [m]")->capture_default_str();
  app.add_option("--overlap-iou", opt.overlap_iou, "vehicle box overlap: the BEV IoU a good box reaches")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto truth = rt::eval::read_truth_jsonl(truth_path);
    const auto tracks = rt::eval::read_tracks_jsonl(tracks_path);
    const auto r = rt::eval::evaluate(truth, tracks, opt);
    std::cout << rt::eval::result_table(r);
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      out << rt::eval::result_json(r) << "\n";
      if (!out) throw std::runtime_error(json_path + ": cannot write");
    }
    if (!traffic_config.empty()) {
      const rt::TrafficConfig tc = rt::load_config(traffic_config).traffic;
      if (!tc.enabled()) throw std::runtime_error(traffic_config + ": key 'traffic': expected lines or zones, got none");
      const auto score =
          rt::eval::score_traffic(rt::eval::traffic_of_truth(tc, truth), rt::eval::traffic_of_tracks(tc, tracks, opt));
      std::cout << rt::eval::traffic_table(score);
      if (!traffic_json.empty()) {
        std::ofstream out(traffic_json);
        out << rt::eval::traffic_json(score) << "\n";
        if (!out) throw std::runtime_error(traffic_json + ": cannot write");
      }
    }
    if (!plots_dir.empty()) {
      for (const auto& f : rt::eval::write_plots(plots_dir, truth, tracks, r)) std::cout << "wrote " << f << "\n";
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roadside-eval: %s\n", e.what());
    return 1;
  }
  return 0;
}
