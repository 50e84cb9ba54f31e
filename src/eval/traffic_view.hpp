// What roadside-view draws of the traffic stage (docs/traffic.md): the
// lines and zones, their counts as the recording goes, and the events where
// and when they were found. The counts and events are the traffic stage's
// own, fed with the recording's confirmed tracks.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "eval/metrics.hpp"
#include "traffic/traffic_config.hpp"

namespace rt::eval {

struct TrafficZoneView {
  std::string name;
  std::string kind;  // "line", "lane", "stop_area", "crosswalk", "carriageway", "approach" (no geometry)
  std::vector<std::array<double, 2>> vertices;  // a line: its two ends [m]
  double heading = 0.0;                         // [rad] direction of travel (lines: the counted one; directed lanes)
  bool directed = false;
};
struct TrafficEventView {
  double t = 0.0;  // [s] sensor time
  std::string kind;
  double x = 0.0, y = 0.0;  // [m]
  std::string label;        // "pet 0.95 s", "wrong_way 9.0 m/s", ...
};
struct TrafficTimeline {
  std::vector<TrafficZoneView> zones;            // lines, then zones, then approaches
  std::vector<std::vector<std::string>> labels;  // per recorded frame, per entry of zones
  std::vector<TrafficEventView> events;
};

// The stage over `tracks` with config's zones, one interval over the whole
// recording: after each frame, each line's, zone's and approach's label
// (name and counts so far; zones with their occupancy and queue).
TrafficTimeline traffic_timeline(const TrafficConfig& config, const std::vector<TrackFrame>& tracks, const EvalOptions& opt);

}  // namespace rt::eval
