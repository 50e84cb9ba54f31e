// JSON-lines readers, the report, and the plots on disk.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/metrics.hpp"
#include "eval/plots.hpp"

namespace fs = std::filesystem;

TEST_CASE("readers: schemas of the recording and the truth, errors name file and line", "[eval][io]") {
  const auto dir = fs::temp_directory_path() / "rt_eval_io";
  fs::create_directories(dir);
  {
    std::ofstream t(dir / "tracks.jsonl");
    t << R"({"sensor_id": "s1", "frame": 3, "stamp": 1700000000.25, "latency_ms": 21.5, "objects": [{"id": 7, "class": "cyclist", "class_probs": [0.1, 0.6, 0.1, 0.1, 0.05, 0.05], "existence": 0.8, "x": 1, "y": 2, "z": 0.9, "l": 1.8, "w": 0.6, "h": 1.7, "yaw": 0.5, "vx": 4, "vy": 0.1, "yaw_rate": 0.01, "lat": 50.1, "lon": 6.1}]})"
      << "\n\n";
    t << R"({"sensor_id": "s1", "frame": 4, "stamp": 1700000000.35, "objects": []})"
      << "\n";
    std::ofstream g(dir / "truth.jsonl");
    g << R"({"frame": 0, "stamp": 1700000000.25, "actors": [{"id": 2, "class": "truck", "x": 1, "y": 2, "z": 1.8, "l": 10, "w": 2.5, "h": 3.6, "yaw": 0, "vx": 5, "vy": 0, "hits": 311}]})"
      << "\n";
    std::ofstream b(dir / "bad.jsonl");
    b << R"({"frame": 0, "stamp": 1, "actors": []})"
      << "\n"
      << "{not json\n";
  }
  const auto t = rt::eval::read_tracks_jsonl((dir / "tracks.jsonl").string());
  REQUIRE(t.size() == 2);
  CHECK(t[0].latency_ms == 21.5);
  CHECK(std::isnan(t[1].latency_ms));
  REQUIRE(t[0].objects.size() == 1);
  CHECK(t[0].objects[0].cls == rt::ObjectClass::kCyclist);
  CHECK(t[0].objects[0].class_probs[1] == 0.6);
  CHECK(t[0].objects[0].yaw_rate == 0.01);
  const auto g = rt::eval::read_truth_jsonl((dir / "truth.jsonl").string());
  REQUIRE(g.size() == 1);
  CHECK(g[0].objects[0].cls == rt::ObjectClass::kTruck);
  CHECK(g[0].objects[0].hits == 311);
  CHECK_THROWS_WITH(rt::eval::read_truth_jsonl((dir / "bad.jsonl").string()), Catch::Contains("bad.jsonl:2"));
  CHECK_THROWS_WITH(rt::eval::read_tracks_jsonl((dir / "missing.jsonl").string()), Catch::Contains("missing.jsonl"));
  fs::remove_all(dir);
}

TEST_CASE("evaluate: the report's JSON carries the figures, plots are written", "[eval][report]") {
  std::vector<rt::eval::TruthFrame> truth;
  std::vector<rt::eval::TrackFrame> tracks;
  for (int k = 0; k < 30; ++k) {
    rt::eval::TruthFrame g;
    g.stamp = 10 + 0.1 * k;
    rt::eval::TruthObject a;
    a.id = 1;
    a.x = k * 0.5;
    a.l = 4.5;
    a.w = 1.8;
    a.h = 1.5;
    a.vx = 5;
    a.hits = 100;
    g.objects.push_back(a);
    truth.push_back(g);
    rt::eval::TrackFrame t;
    t.stamp = g.stamp + 0.004;
    t.latency_ms = 20 + k;
    rt::eval::TrackObject o;
    o.id = 3;
    o.x = a.x + 0.2;
    o.l = 4.2;
    o.w = 1.9;
    o.h = 1.5;
    o.vx = 5;
    o.cls = rt::ObjectClass::kCar;
    o.existence = 0.9;
    t.objects.push_back(o);
    tracks.push_back(t);
  }
  const auto r = rt::eval::evaluate(truth, tracks, rt::eval::EvalOptions{});
  const auto j = nlohmann::json::parse(rt::eval::result_json(r));
  CHECK(j.at("clear_mot").at("mota").get<double>() == Approx(1.0));
  CHECK(j.at("clear_mot").at("motp_m").get<double>() == Approx(0.2));
  CHECK(j.at("hota").at("hota").get<double>() == Approx(std::sqrt(18.0 / 19.0 * 18.0 / 19.0)).epsilon(1e-6));
  CHECK(j.at("errors").at("pose_rmse_m").get<double>() == Approx(0.2));
  CHECK(j.at("latency_ms").at("p50").get<double>() == Approx(34.5));
  CHECK(j.at("objects").at("missed") == 0);
  CHECK(rt::eval::result_table(r).find("MOTA") != std::string::npos);
  const auto dir = fs::temp_directory_path() / "rt_eval_plots";
  const auto files = rt::eval::write_plots(dir.string(), truth, tracks, r);
  CHECK(files.size() == 4);
  for (const auto& f : files) CHECK(fs::file_size(f) > 5000);
  rt::eval::FrameView v;
  v.tracks = &tracks[5];
  v.truth = &truth[5];
  v.points = {5, 0, 0.5, 6, 1, 1.0};
  rt::eval::draw_frame_png((dir / "frame.png").string(), v);
  CHECK(fs::file_size(dir / "frame.png") > 5000);
  fs::remove_all(dir);
}

#if defined(__SANITIZE_ADDRESS__)
// Fontconfig (under cairo's text) keeps a process-wide cache that it frees
// only in FcFini(); LeakSanitizer would report it at exit. Not ours.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
#endif
