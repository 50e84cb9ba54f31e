// The traffic measures (docs/traffic.md) scored against the simulator's
// ground truth. The true values are the traffic stage's definitions applied
// to the simulator's exact boxes (every actor, its true id, class, pose and
// velocity, each frame); the measured ones are the same stage fed with the
// recorded confirmed tracks. Both runs use one interval spanning the
// recording, closed at its end. The difference is then what perception and
// tracking cost the traffic figures.
//
// Targets (issue "what a traffic centre asks for", docs/traffic.md):
//   counts and turning movements   vehicles exact; pedestrians, cyclists, others within 1 per 50
//   mean speed                     within 1 km/h; 85th percentile within 2 km/h
//   occupancy                      within 2 points
//   queue                          longest queue within one vehicle
//   events                         every true one reported (PET within 0.2 s, TTC within 0.3 s,
//                                  wrong way and pedestrian within 1 s of the true report), none false
// Headways and gaps are reported beside them, without a target.
#pragma once

#include <string>
#include <vector>

#include "eval/metrics.hpp"
#include "traffic/traffic_config.hpp"
#include "traffic/traffic_measures.hpp"

namespace rt::eval {

// One closed statistics sample with its own copy of the name.
struct NamedStats {
  std::string name;
  ZoneStats stats;
};
struct NamedEvent {
  std::string zone;
  TrafficEvent event;
};
struct TrafficRun {
  std::vector<NamedStats> stats;  // one per line, zone and approach
  std::vector<NamedEvent> events;
};

// The stage over the truth frames (every actor) and over the recorded
// frames (the confirmed tracks), with `config`'s zones and thresholds and a
// single interval.
TrafficRun traffic_of_truth(const TrafficConfig& config, const std::vector<TruthFrame>& truth);
TrafficRun traffic_of_tracks(const TrafficConfig& config, const std::vector<TrackFrame>& tracks, const EvalOptions& opt);

struct TrafficRow {
  std::string zone, kind, measure, cls;  // cls "" when the measure is not per class
  double truth = 0.0, measured = 0.0;
  double tolerance = -1.0;  // < 0: reported without a target
  bool ok = true;
};
struct TrafficEventRow {
  std::string kind;
  double truth_t = kNaN, measured_t = kNaN;  // [s] sensor time; NaN: none
  double truth_value = kNaN, measured_value = kNaN;
  double x = kNaN, y = kNaN;
  std::string parties;      // the classes of the parties: "car", "car+pedestrian"
  double tolerance = -1.0;  // on the value (PET, TTC) [s]
  bool ok = true;           // matched and within tolerance
};
struct TrafficScore {
  std::vector<TrafficRow> rows;
  std::vector<TrafficEventRow> events;
  int checked = 0, met = 0;  // targets
  int events_true = 0, events_missed = 0, events_false = 0;
};

TrafficScore score_traffic(const TrafficRun& truth, const TrafficRun& measured);
std::string traffic_table(const TrafficScore& s);
std::string traffic_json(const TrafficScore& s);

}  // namespace rt::eval
