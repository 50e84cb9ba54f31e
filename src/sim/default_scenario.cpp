// The embedded default: a busy four-way intersection 15 m in front of the
// paper's node (5.9 m high, pitch 20 deg down, roll 180 deg). The main road runs
// along x (lanes at y = -1.75 eastbound, +1.75 westbound), the cross road along
// y at x = 15 (x = 16.75 northbound, 13.25 southbound). Cars go straight, turn
// left and right and stop at the stop lines; a truck waits and crosses; cyclists
// use the bike lanes; pedestrians cross at the crosswalk and walk the sidewalk.
// Every actor enters and leaves outside the 30 m / 120 deg field of view
// within the 60 s, so the scenario loops without anything popping up in view.
#include "sim/scenario.hpp"

namespace rt::sim {
namespace {

ActorSpec actor(int id, ObjectClass c, double start, double speed, std::vector<Waypoint> wps) {
  ActorSpec a;
  a.id = id;
  a.cls = c;
  const auto s = default_size(c);
  a.l = s[0];
  a.w = s[1];
  a.h = s[2];
  a.start_s = start;
  a.speed = speed;
  a.waypoints = std::move(wps);
  if (c == ObjectClass::kPedestrian) {
    a.accel = 0.8;
    a.decel = 1.0;
    a.turn_radius = 0.5;
  }
  return a;
}

Waypoint wp(double x, double y, double speed = -1.0, double stop = 0.0) { return Waypoint{x, y, speed, stop}; }

}  // namespace

Scenario default_scenario() {
  Scenario sc;
  sc.name = "builtin_intersection";
  sc.source = "<built-in>";
  sc.seed = 20240611;
  sc.duration_s = 60.0;
  sc.sensor.preset = "e1r";
  sc.mounting = MountingConfig{};  // the paper's node
  sc.effects.range_noise_m = 0.02;
  sc.effects.dropout = 0.005;
  sc.effects.rolling_shutter = true;
  using C = ObjectClass;
  sc.actors = {
      actor(1, C::kCar, 1.0, 10.0, {wp(-15, -1.75), wp(45, -1.75)}),
      actor(2, C::kCyclist, 2.0, 5.0, {wp(-10, -4.0), wp(45, -4.0)}),
      actor(3, C::kTruck, 3.0, 7.0, {wp(13.25, 40), wp(13.25, 8.5, -1, 4.0), wp(13.25, -40)}),
      actor(4, C::kPedestrian, 5.0, 1.4, {wp(8, -16), wp(8, -6.5, -1, 2.0), wp(8, 16)}),
      actor(5, C::kCar, 6.0, 9.0, {wp(45, 1.75), wp(-15, 1.75)}),
      actor(6, C::kPedestrian, 8.0, 1.3, {wp(-5, -7.0), wp(40, -7.0)}),
      actor(7, C::kPedestrian, 8.5, 1.3, {wp(-5.5, -7.7), wp(39.5, -7.7)}),
      actor(8, C::kCar, 18.0, 9.0, {wp(-15, -1.75), wp(16.75, -1.75), wp(16.75, 40)}),
      actor(9, C::kCyclist, 20.0, 4.5, {wp(45, 4.0), wp(-10, 4.0)}),
      actor(10, C::kCar, 25.0, 9.0, {wp(45, 1.75), wp(22, 1.75, -1, 3.0), wp(16.75, 1.75), wp(16.75, 40)}),
      actor(11, C::kPedestrian, 30.0, 1.4, {wp(35, 8.0), wp(2, 8.0)}),
      actor(12, C::kCar, 35.0, 9.0, {wp(16.75, -40), wp(16.75, 40)}),
      actor(13, C::kMotorcycle, 40.0, 13.0, {wp(-20, -1.75), wp(50, -1.75)}),
      actor(14, C::kCar, 44.0, 10.0, {wp(-15, -1.75), wp(9, -1.75, -1, 4.0), wp(45, -1.75)}),
      actor(15, C::kTruck, 45.0, 8.0, {wp(50, 1.75), wp(-20, 1.75)}),
      actor(16, C::kCyclist, 38.0, 5.0, {wp(18.5, 35), wp(18.5, 4.5), wp(18.5, -35)}),
  };
  sc.poles = {{11, -5, 0.15, 5.0}, {19, -5, 0.15, 5.0}, {11, 5, 0.15, 5.0}, {19, 5, 0.15, 5.0}};
  sc.walls = {{-5, -12, 10, -12, 8.0, 0.4}, {21, -12, 40, -12, 8.0, 0.4}, {-5, 12, 10, 12, 8.0, 0.4}, {21, 12, 40, 12, 8.0, 0.4}};
  sc.trees = {{5, -9.5, 0.15, 2.5, 1.8, 0.25, 0.4, 0.35},
              {26, -9.5, 0.15, 2.5, 1.8, 0.25, 0.35, 0.35},
              {5, 9.5, 0.15, 2.5, 1.8, 0.25, 0.45, 0.35},
              {27, 9.5, 0.15, 2.5, 1.8, 0.25, 0.3, 0.35}};
  return sc;
}

}  // namespace rt::sim
