// Levelling on roadside-sim captures: random scenes from tools/scenegen.py
// (their `mounting:` is the truth) and library scenarios are rendered by the
// simulator binary, read back through the daemon's frame source, and the fit
// must recover height, roll and pitch within 0.05 m and 0.1 deg. The tool's
// fragment must load in the daemon's config loader with the same values.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "calibrate/level_source.hpp"
#include "config/config_loader.hpp"
#include "ingest/frame_source_factory.hpp"
#include "process.hpp"
#include "sim/scenario.hpp"

using rt::calibrate::GroundFitOptions;
using rt::calibrate::LevelResult;
using rt::test::Child;

namespace {

double wrap(double a) {
  while (a > 180.0) a -= 360.0;
  while (a <= -180.0) a += 360.0;
  return a;
}

// Runs a program to its end; returns its exit code, stdout in `out`.
int run(const std::vector<std::string>& argv, std::string* out = nullptr, int timeout_s = 120) {
  Child c(argv);
  std::string line, all;
  while (c.read_line(line, std::chrono::seconds(timeout_s))) all += line + "\n";
  if (out) *out = all;
  return c.wait_exit(std::chrono::seconds(timeout_s));
}

std::string temp_dir(const char* tag) {
  std::string t = std::string("/tmp/rt-calibrate-") + tag + "-XXXXXX";
  REQUIRE(mkdtemp(t.data()) != nullptr);
  return t;
}

// Renders a scenario with roadside-sim (shortened) into dir.
void simulate(const std::string& scenario, const std::string& dir, double duration_s) {
  REQUIRE(run({rt::test::binary("tools/sim/roadside-sim"), scenario, dir, "--duration", std::to_string(duration_s)}) == 0);
}

rt::SourceConfig sim_capture(const std::string& dir) {
  rt::SourceConfig src;
  src.type = rt::SourceType::kPcap;
  src.family = rt::SensorFamily::kOuster;
  src.pcap = dir + "/capture.pcap";
  src.metadata = dir + "/metadata.json";
  src.replay_speed = 0;
  return src;
}

LevelResult level_capture(const std::string& dir, const GroundFitOptions& o) {
  auto source = rt::make_frame_source(sim_capture(dir));
  return rt::calibrate::level_source(*source, o, {});
}

// The scene's mounting, as the simulator reads it (the truth).
rt::MountingConfig truth_of(const std::string& scenario) { return rt::sim::load_scenario(scenario).mounting; }

void check_close(const rt::MountingConfig& fit, const rt::MountingConfig& truth) {
  INFO("fit height " << fit.height << " roll " << fit.roll_deg << " pitch " << fit.pitch_deg << "; truth height " << truth.height
                     << " roll " << truth.roll_deg << " pitch " << truth.pitch_deg);
  CHECK(std::abs(fit.height - truth.height) <= 0.05);
  CHECK(std::abs(wrap(fit.roll_deg - truth.roll_deg)) <= 0.1);
  CHECK(std::abs(fit.pitch_deg - truth.pitch_deg) <= 0.1);
}

}  // namespace

TEST_CASE("calibrate: plane and mounting convert both ways, upside down included", "[calibrate]") {
  for (double roll : {0.0, 3.0, -7.0, 180.0, -175.0, 170.0}) {
    for (double pitch : {-20.0, 0.0, 12.5, 30.0, 60.0}) {
      for (double yaw : {0.0, 33.0}) {
        const rt::MountingConfig m{.height = 6.2, .roll_deg = roll, .pitch_deg = pitch, .yaw_deg = yaw};
        const auto p = rt::calibrate::plane_from_mounting(m);
        // The sensor's origin is 6.2 m above the plane; a base-frame ground point lies on it.
        CHECK(p.distance(0, 0, 0) == Approx(6.2));
        const auto inv = rt::sensor_to_base(m).inverse();
        const auto q = inv.apply(4.0, -3.0, 0.0);
        CHECK(std::abs(p.distance(q[0], q[1], q[2])) < 1e-9);
        const auto back = rt::calibrate::mounting_from_plane(p, yaw);
        CHECK(back.height == Approx(6.2));
        CHECK(std::abs(wrap(back.roll_deg - roll)) < 1e-9);
        CHECK(back.pitch_deg == Approx(pitch));
      }
    }
  }
}

TEST_CASE("calibrate: roadside-sim scenes, mounting recovered within 0.05 m and 0.1 deg", "[calibrate][sim]") {
  const std::string dir = temp_dir("scenes");
  // Random scenes (tools/scenegen.py; neither the train nor the test set):
  // upright and upside down, shaken and still, 120 and 360 deg sensors. And
  // the library's shaken scene.
  std::vector<std::string> scenes;
  for (int seed : {201, 202, 203, 204}) {
    const std::string out = dir + "/gen" + std::to_string(seed);
    REQUIRE(run({"/usr/bin/env", "python3", rt::test::source("tools/scenegen.py"), "--seed", std::to_string(seed), "--out", out,
                 "--build", RT_BINARY_DIR}) == 0);
    for (const auto& e : std::filesystem::directory_iterator(out)) scenes.push_back(e.path().string());
  }
  scenes.push_back(rt::test::source("tests/scenarios/wind_shake.yaml"));
  scenes.push_back(rt::test::source("tests/scenarios/straight_road.yaml"));
  int upside_down = 0, upright = 0;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const auto& scene = scenes[i];
    INFO(scene);
    const auto truth = truth_of(scene);
    (std::abs(wrap(truth.roll_deg)) > 90 ? upside_down : upright)++;
    const std::string cap = dir + "/cap" + std::to_string(i);
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    simulate(scene, cap, 2.0);  // 20 frames: the sanitizer builds run 5-10 times slower; 10 frames fit within 0.05 deg
#else
    simulate(scene, cap, 6.0);
#endif
    // No hint: the best-supported hemisphere.
    GroundFitOptions o;
    const auto r = level_capture(cap, o);
    REQUIRE(r.ok);
    check_close(r.mounting, truth);
    CHECK(r.frames_fitted >= r.frames * 9 / 10);
    CHECK(r.ground_rms_m < 0.05);
    CHECK(!r.ambiguous);
    CHECK(!r.sectors.empty());
    // The configured roll as the hint: the same answer.
    o.roll_hint_deg = truth.roll_deg;
    const auto h = level_capture(cap, o);
    REQUIRE(h.ok);
    check_close(h.mounting, truth);
    // The hint of the other hemisphere: there is no ceiling, so no ground.
    o.roll_hint_deg = std::abs(wrap(truth.roll_deg)) > 90 ? 0.0 : 180.0;
    const auto w = level_capture(cap, o);
    CHECK(!w.ok);
    CHECK(w.reason.find("no ground plane") != std::string::npos);
  }
  CHECK(upside_down >= 1);
  CHECK(upright >= 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("calibrate: the tool's fragment loads in the daemon's config with the fitted mounting", "[calibrate][tool]") {
  const std::string dir = temp_dir("tool");
  const std::string scene = rt::test::source("tests/scenarios/straight_road.yaml");
  simulate(scene, dir, 3.0);
  std::string out;
  REQUIRE(run({rt::test::binary("tools/calibrate/roadside-calibrate"), "--family", "ouster", "--pcap", dir + "/capture.pcap",
               "--metadata", dir + "/metadata.json", "--yaw", "12.5", "-o", dir + "/fragment.yaml"},
              &out) == 0);
  INFO(out);
  CHECK(out.find("ground_rms_m") != std::string::npos);
  CHECK(out.find("sectors") != std::string::npos);
  CHECK(out.find("yaw is not observable") != std::string::npos);
  const rt::DaemonConfig cfg = rt::load_config(dir + "/fragment.yaml");
  check_close(cfg.mounting, truth_of(scene));
  CHECK(cfg.mounting.yaw_deg == 12.5);  // kept, not fitted
  // The daemon's config with that mounting's roll flipped is the hint of the
  // wrong hemisphere: the tool says why it cannot level, exit 2.
  std::ofstream(dir + "/site.yaml") << "source:\n  type: pcap\n  pcap: " << dir << "/capture.pcap\n  metadata: " << dir
                                    << "/metadata.json\nmounting:\n  roll_deg: 0\n";
  std::string refused;
  CHECK(run({rt::test::binary("tools/calibrate/roadside-calibrate"), "--config", dir + "/site.yaml"}, &refused) == 2);
  CHECK(refused.find("NOT LEVELLED") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("calibrate: the drift monitor reports a tilted mounting, not a right one", "[calibrate][drift]") {
  const std::string dir = temp_dir("drift");
  const std::string scene = rt::test::source("tests/scenarios/straight_road.yaml");
  simulate(scene, dir, 2.0);
  const auto truth = truth_of(scene);
  rt::MountingConfig knocked = truth;
  knocked.pitch_deg += 1.0;  // the head knocked down by a degree
  rt::MountingConfig sagged = truth;
  sagged.height += 0.3;
  rt::calibrate::DriftMonitor right(truth, {}, 0.5, 0.1), tilted(knocked, {}, 0.5, 0.1), low(sagged, {}, 0.5, 0.1);
  auto source = rt::make_frame_source(sim_capture(dir));
  rt::Frame f;
  int frames = 0;
  double max_tilt_right = 0;
  for (rt::SourceStatus st; (st = source->next(f, std::chrono::milliseconds(200))) != rt::SourceStatus::kEnd;) {
    if (st != rt::SourceStatus::kFrame) continue;
    ++frames;
    const auto c = right.check(f.points);
    REQUIRE(c.fitted);
    max_tilt_right = std::max(max_tilt_right, c.tilt_deg);
    const auto t = tilted.check(f.points);
    CHECK(t.tilt_deg == Approx(1.0).margin(0.1));
    const auto h = low.check(f.points);
    CHECK(h.height_m == Approx(-0.3).margin(0.02));
  }
  REQUIRE(frames >= 10);
  CHECK(max_tilt_right < 0.1);
  CHECK(!right.drifted());
  CHECK(right.events() == 0);
  CHECK(tilted.drifted());
  CHECK(tilted.events() == 1);
  CHECK(low.drifted());
  std::filesystem::remove_all(dir);
}
