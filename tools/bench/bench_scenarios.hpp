// The benchmark's scenarios (issue 5, S0..S6, and the scaling sweeps) and the
// frame store: frames rendered by the simulator, encoded as Ouster packets,
// decoded by the real rt::OusterDecoder (the daemon's decode and frame
// assembly), then kept in memory so the measured loop runs only the stages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/frame.hpp"
#include "preprocess/preprocess_config.hpp"
#include "sim/scenario.hpp"

namespace rt::bench {

struct ScenarioDef {
  std::string name;
  std::string description;
  // Denser sensors are composed of E1R-class sub-sensors turned by a fraction
  // of the column spacing about the base z axis, so their columns interleave
  // (the simulator's SensorSpec has no beam/column count: see bench.md).
  int sub_sensors = 1;
  int actors = 0;
  bool touching_pedestrians = false;  // pedestrians walking in pairs, shoulder to shoulder
  bool bus_beside_pole = false;       // a 12 m bus parked 3 m from the sensor's pole
  double scatter_fraction = 0.0;      // rain / blockage: this share of returns moved along its ray
  std::uint64_t seed = 1;
};

// S0..S6 of the issue.
std::vector<ScenarioDef> standard_scenarios();
// The scaling sweeps: points (1..12 sub-sensors, 20 objects) and objects (10..200, one sensor).
std::vector<ScenarioDef> points_sweep();
std::vector<ScenarioDef> objects_sweep();

// Every scenario stands in a street canyon: building facades across and along
// the view (so the upward beams return, as at a real site). These crop boxes
// remove them, as the paper's static crop boxes do.
std::vector<CropBox> static_crop_boxes();

// The simulator scenario of one sub-sensor (k < def.sub_sensors).
sim::Scenario make_scenario(const ScenarioDef& def, int sub_sensor);

struct FrameStore {
  std::vector<Frame> frames;  // sensor frame of sub-sensor 0, stamps of the simulator
  std::int64_t period_ns = 100000000;
  std::size_t max_points = 0;  // largest frame
  std::size_t bytes = 0;       // memory held by the frames (capacities)
  double mean_points = 0.0;
  std::uint64_t packets = 0;  // packets decoded to build the store
  std::uint64_t packets_refused = 0;
  double actors_active = 0.0;  // mean actors in the scene per frame (ground truth)
  double actors_seen = 0.0;    // mean actors with at least 10 returns (sub-sensor 0)
};

// Renders `count` consecutive frames of `def` and decodes them.
FrameStore generate_frames(const ScenarioDef& def, std::size_t count);

}  // namespace rt::bench
