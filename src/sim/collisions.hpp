// Physical consistency of a scenario: no two actors may occupy the same space
// (a lidar cannot see two objects in one place, and a tracker scored against
// such a scene is scored against the impossible).
#pragma once

#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace rt::sim {

struct Collision {
  int a = 0, b = 0;      // actor ids
  double t_first = 0.0;  // [s] first sampled time of overlap
  double t_last = 0.0;   // [s] last one
  double depth = 0.0;    // [m] deepest penetration of the two footprints
};

// Samples every actor's footprint (l x w at its pose) at `step_s` over the
// scenario and returns the pairs whose footprints overlap by more than
// `tolerance_m` (two pedestrians walking shoulder to shoulder may touch).
std::vector<Collision> find_collisions(const Scenario& sc, double step_s = 0.05, double tolerance_m = 0.05);

// "actors 2 (car) and 3 (truck) overlap by 1.2 m from t = 2.75 s to 9.00 s"
std::string describe(const Scenario& sc, const Collision& c);

}  // namespace rt::sim
