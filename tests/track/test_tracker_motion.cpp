// Motion cases of the tracker: rolling shutter, partial visibility, turning.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "observer_scene.hpp"
#include "tracker_rig.hpp"
#include "track/tracker.hpp"

using rt::PointCloud;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kFrameNs = 100'000'000;
}  // namespace

TEST_CASE("Tracker: the rolling shutter offset is compensated with the track's velocity", "[track][motion]") {
  // The car's points are taken 40 ms after the stamp: they show it 0.4 m further on.
  rt::test::TrackerRig rig(4);
  auto& [tracker, rng, pc, out, st] = rig;
  const double v = 10.0, dt_points = 0.040;
  double err = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double t = k * 0.1;
    pc.clear();
    rt::test::add_box(pc, {6.0 + v * (t + dt_points), -4.0, 0.0, 4.5, 1.8, 1.5}, rng, 0.1, 0.02, 1.0, 0.3, 40'000'000U);
    tracker.step(pc, 2'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    err = out.objects[0].state[0] - (6.0 + v * t);  // the position at the stamp
  }
  INFO("along-track error at the stamp " << err);
  CHECK(std::abs(err) < 0.12);  // uncompensated it would be 0.4 m
}

TEST_CASE("Tracker: a car leaving the field of view keeps its size and a centre beyond the visible part", "[track][motion]") {
  rt::test::TrackerRig rig(5);
  auto& [tracker, rng, pc, out, st] = rig;
  double worst = 0.0, worst_len = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double x = 8.0 + 0.5 * k;  // 5 m/s
    pc.clear();
    // Fully visible for 2 s, then its front half is cut off (the FOV edge, or
    // an occluder): the side shows half its length, the rear stays whole.
    PointCloud all;
    rt::test::add_box(all, {x, 6.0, 0.0, 4.5, 1.8, 1.5}, rng);
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (k < 20 || all.x[i] <= x) pc.push_back(all.x[i], all.y[i], all.z[i]);
    }
    tracker.step(pc, 3'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    if (k >= 22) {
      worst = std::max(worst, std::hypot(out.objects[0].state[0] - x, out.objects[0].state[1] - 6.0));
      worst_len = std::max(worst_len, std::abs(out.objects[0].dims[0] - 4.5));
    }
  }
  INFO("worst centre error " << worst << " m, worst length error " << worst_len << " m");
  CHECK(worst < 0.35);     // the measured half box alone would be ~1.1 m off
  CHECK(worst_len < 0.5);  // the length does not collapse to the visible half at once
}

TEST_CASE("Tracker: a turning car's heading and yaw rate follow the turn", "[track][motion]") {
  rt::test::TrackerRig rig(6);
  auto& [tracker, rng, pc, out, st] = rig;
  const double R = 15.0, v = 6.0, w = v / R;  // 0.4 rad/s
  double yaw_err = 0.0, rate_err = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double t = k * 0.1;
    const double a = -0.5 * kPi + w * t;  // on a circle about (10, 18) starting at (10, 3), counter-clockwise
    const double x = 10.0 + R * std::cos(a), y = 18.0 + R * std::sin(a);
    pc.clear();
    rt::test::add_box(pc, {x, y, a + 0.5 * kPi, 4.5, 1.8, 1.5}, rng);
    tracker.step(pc, 4'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    if (k >= 25) {
      yaw_err = std::max(yaw_err, std::abs(std::remainder(out.objects[0].state[4] - (a + 0.5 * kPi), 2.0 * kPi)));
      rate_err = std::max(rate_err, std::abs(out.objects[0].state[5] - w));
    }
  }
  INFO("worst heading error " << yaw_err * 180.0 / kPi << " deg, worst yaw rate error " << rate_err << " rad/s");
  CHECK(yaw_err < 4.0 * kPi / 180.0);
  CHECK(rate_err < 0.15);
}
