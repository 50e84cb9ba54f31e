// Actor motion: stops, turns, start and end.
#include <catch2/catch.hpp>
#include <cmath>

#include "sim/trajectory.hpp"


TEST_CASE("trajectory: straight, waits at a stop, ends at the last waypoint", "[sim][trajectory]") {
  rt::sim::ActorSpec a;
  a.start_s = 2.0;
  a.speed = 10.0;
  a.waypoints = {{0, 0, -1, 0}, {50, 0, -1, 3.0}, {100, 0, -1, 0}};
  const rt::sim::Trajectory t(a);
  CHECK_FALSE(t.at(1.9).active);
  const auto p0 = t.at(2.0);
  REQUIRE(p0.active);
  CHECK(p0.x == Approx(0.0).margin(1e-6));
  // Cruising at 10 m/s after the first seconds.
  const auto p1 = t.at(5.0);
  CHECK(p1.vx == Approx(10.0).margin(0.05));
  CHECK(p1.yaw == Approx(0.0).margin(1e-9));
  // Find the stop: some interval of >= 3 s at x = 50 with zero speed.
  double first = -1, last = -1;
  for (double s = 2.0; s < t.end_time(); s += 0.05) {
    const auto p = t.at(s);
    if (std::abs(p.x - 50.0) < 1e-6 && std::hypot(p.vx, p.vy) < 1e-9) {
      if (first < 0) first = s;
      last = s;
    }
  }
  REQUIRE(first > 0);
  CHECK(last - first == Approx(3.0).margin(0.1));
  // Braking is comfortable: no deceleration beyond a.decel (+ step tolerance),
  // except the last 0.1 s where the 20 ms steps of the table reach v = 0.
  double vmax_drop = 0;
  for (double s = 2.0; s < first - 0.1; s += 0.02) vmax_drop = std::max(vmax_drop, (t.at(s).vx - t.at(s + 0.02).vx) / 0.02);
  CHECK(vmax_drop <= a.decel * 1.1 + 0.2);
  CHECK_FALSE(t.at(t.end_time() + 0.1).active);
  CHECK(t.at(t.end_time()).x == Approx(100.0).margin(0.05));
}

TEST_CASE("trajectory: a left turn is rounded and slowed to the lateral acceleration", "[sim][trajectory]") {
  rt::sim::ActorSpec a;
  a.speed = 12.0;
  a.turn_radius = 6.0;
  a.lateral_accel = 2.0;
  a.waypoints = {{-40, 0, -1, 0}, {0, 0, -1, 0}, {0, 40, -1, 0}};
  const rt::sim::Trajectory t(a);
  double min_v = 1e9, max_lat = 0, last_yaw = 0;
  bool monotone = true;
  for (double s = 0; s < t.end_time(); s += 0.05) {
    const auto p = t.at(s);
    const double v = std::hypot(p.vx, p.vy);
    if (std::hypot(p.x, p.y) < 6) min_v = std::min(min_v, v);
    max_lat = std::max(max_lat, std::abs(v * p.yaw_rate));
    if (p.yaw < last_yaw - 1e-6) monotone = false;
    last_yaw = p.yaw;
  }
  CHECK(monotone);  // turns left only, no heading jumps back
  CHECK(last_yaw == Approx(M_PI / 2).margin(0.02));
  CHECK(min_v < 5.0);          // slowed for the corner (12 m/s would be 24 m/s^2 at 6 m)
  CHECK(max_lat < 2.0 * 1.5);  // about the configured lateral acceleration
}

TEST_CASE("trajectory: one waypoint is a parked actor for the whole scenario", "[sim][trajectory]") {
  rt::sim::ActorSpec a;
  a.yaw_deg = 90;
  a.waypoints = {{3, 4, -1, 0}};
  const rt::sim::Trajectory t(a);
  const auto p = t.at(123.0);
  CHECK(p.active);
  CHECK(p.x == 3.0);
  CHECK(p.yaw == Approx(M_PI / 2));
  CHECK(p.vx == 0.0);
}
