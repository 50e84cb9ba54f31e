// Directions of travel learned from traffic (tracking.learned_lanes).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <unistd.h>

#include "track/learned_lanes.hpp"
#include "track/observer_scene.hpp"
#include "track/tracker.hpp"
#include "tracker_rig.hpp"

namespace {
constexpr double kPi = 3.14159265358979323846;

rt::LearnedLanes grid(int min_votes = 3) {
  rt::LearnedLanesConfig c;
  c.enabled = true;
  c.min_votes = min_votes;
  rt::LearnedLanes l;
  l.configure(c, rt::MountingConfig{});
  return l;
}

// `n` tracks driving along y = y0 from x0 to x1 at speed v (sign: direction).
void drive(rt::LearnedLanes& l, int n, double y0, double x0, double x1, double v) {
  for (int k = 0; k < n; ++k) {
    std::uint32_t cell = rt::LearnedLanes::kNoCell;
    const double dir = x1 > x0 ? 1.0 : -1.0;
    for (double x = x0; dir * (x1 - x) >= 0.0; x += dir * v * 0.1) l.observe(x, y0, dir * v, 0.0, 0.0, cell);
  }
}
}  // namespace

TEST_CASE("learned lanes: one-way traffic teaches its direction, opposing or sparse votes teach none", "[track][lanes]") {
  auto l = grid();
  drive(l, 3, 3.0, 30.0, 5.0, 10.0);   // three cars toward the sensor along y = 3
  drive(l, 3, -3.0, 5.0, 30.0, 10.0);  // three away from it along y = -3
  double h = 0.0;
  REQUIRE(l.heading_at(15.0, 3.0, h));
  CHECK(std::cos(h) == Approx(-1.0).margin(1e-6));
  REQUIRE(l.heading_at(15.0, -3.0, h));
  CHECK(std::cos(h) == Approx(1.0).margin(1e-6));
  CHECK_FALSE(l.heading_at(15.0, 10.0, h));  // no traffic there
  SECTION("two cars are too few") {
    auto few = grid();
    drive(few, 2, 3.0, 30.0, 5.0, 10.0);
    CHECK_FALSE(few.heading_at(15.0, 3.0, h));
  }
  SECTION("opposing traffic in one cell teaches no direction") {
    auto both = grid();
    drive(both, 3, 3.0, 30.0, 5.0, 10.0);
    drive(both, 3, 3.0, 5.0, 30.0, 10.0);
    CHECK_FALSE(both.heading_at(15.0, 3.0, h));
  }
  SECTION("slow tracks do not vote") {
    auto slow = grid();
    drive(slow, 5, 3.0, 30.0, 25.0, 1.0);
    CHECK(slow.votes() == 0);
  }
  SECTION("a box beside a learned lane takes the direction of the nearest one along its axis") {
    REQUIRE(l.heading_along(15.0, 6.5, 0.0, 5.0, h));  // 3.5 m from the y = 3 lane, its axis along it
    CHECK(std::cos(h) == Approx(-1.0).margin(1e-6));
    CHECK_FALSE(l.heading_along(15.0, 6.5, 0.5 * kPi, 5.0, h));  // its axis across every lane
    CHECK_FALSE(l.heading_along(15.0, 12.0, 0.0, 5.0, h));       // beyond the reach
  }
}

TEST_CASE("learned lanes: a track's first vote covers the way it came", "[track][lanes]") {
  auto l = grid(1);
  std::uint32_t cell = rt::LearnedLanes::kNoCell;
  l.observe(20.0, 3.0, -10.0, 0.0, 8.0, cell);  // first vote at x = 20, tracked for 8 m before
  double h = 0.0;
  CHECK(l.heading_at(27.0, 3.0, h));        // behind it
  CHECK_FALSE(l.heading_at(30.0, 3.0, h));  // beyond the 8 m
  CHECK_FALSE(l.heading_at(15.0, 3.0, h));  // ahead of it
}

TEST_CASE("learned lanes: saved and reloaded, another mounting discards them", "[track][lanes]") {
  auto l = grid();
  drive(l, 4, 3.0, 30.0, 5.0, 10.0);
  char dir[] = "/tmp/rt-lanes-XXXXXX";
  REQUIRE(mkdtemp(dir) != nullptr);
  const std::string path = std::string(dir) + "/learned-lanes.yaml";
  std::string error;
  REQUIRE(l.save(path, error));
  auto again = grid();
  std::string message;
  REQUIRE(again.load(path, message));
  double h = 0.0;
  REQUIRE(again.heading_at(15.0, 3.0, h));
  CHECK(std::cos(h) == Approx(-1.0).margin(1e-4));
  CHECK(again.votes() == l.votes());
  SECTION("a moved sensor") {
    rt::LearnedLanesConfig c;
    c.enabled = true;
    rt::MountingConfig moved;
    moved.pitch_deg += 2.0;
    rt::LearnedLanes other;
    other.configure(c, moved);
    CHECK_FALSE(other.load(path, message));
    CHECK(message.find("another mounting") != std::string::npos);
    CHECK_FALSE(other.heading_at(15.0, 3.0, h));
  }
  std::remove(path.c_str());
  rmdir(dir);
}

TEST_CASE("learned lanes: a box standing in a learned lane is born facing its traffic (control: not learned)", "[track][lanes]") {
  // Cars drive toward the sensor along y = 3 (heading 180 deg), one after the
  // other; then a car stands in that lane. Its box gives the axis only.
  const auto scene = [](bool learn) {
    rt::TrackingConfig tc;
    tc.learned_lanes.enabled = learn;
    rt::test::TrackerRig r(5, tc);  // every track published from its birth
    auto& [tracker, rng, pc, out, st] = r;
    std::int64_t t = 1'700'000'000'000'000'000;
    for (int car = 0; car < 4; ++car) {
      for (int k = 0; k < 28; ++k, t += 100'000'000) {
        pc.clear();
        rt::test::add_box(pc, {30.0 - 1.0 * k, 3.0, kPi, 4.5, 1.8, 1.5}, rng, 0.2);
        tracker.step(pc, t, out, st);
      }
      for (int k = 0; k < 25; ++k, t += 100'000'000) {  // the road empty: the track is deleted
        pc.clear();
        tracker.step(pc, t, out, st);
      }
    }
    pc.clear();
    rt::test::add_box(pc, {16.0, 3.0, kPi, 4.5, 1.8, 1.5}, rng, 0.2);
    tracker.step(pc, t, out, st);
    pc.clear();
    rt::test::add_box(pc, {16.0, 3.0, kPi, 4.5, 1.8, 1.5}, rng, 0.2);
    tracker.step(pc, t + 100'000'000, out, st);
    REQUIRE(out.objects.size() == 1);
    return std::cos(out.objects[0].state[4]);
  };
  CHECK(scene(true) < -0.95);  // facing the lane's traffic
  CHECK(scene(false) > 0.95);  // control: pointing away from the sensor, the default without a lane
}
