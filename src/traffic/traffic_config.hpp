// Configuration of the traffic measures (docs/traffic.md): count lines,
// polygon zones, approaches (origin zone -> destination zone) and the
// thresholds of the safety events. No zone and no line: the stage is idle.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/config_fields.hpp"
#include "core/polygon.hpp"

namespace rt {

// The frame the zones are drawn in: the base frame or the local map frame.
enum class TrafficFrame { kBase, kMap };

// A segment from `from` to `to`; a track crossing it is counted in the
// direction heading_deg points to (crossings the other way are counted apart).
struct CountLine {
  std::string name;
  std::array<double, 2> from{0.0, 0.0};  // [m]
  std::array<double, 2> to{0.0, 0.0};    // [m]
  double heading_deg = 0.0;              // [deg] counted direction of travel, CCW from x (east in map)

  template <class V> void visit(V& v) {
    v.field("name", name, {.doc = "name of the line (unique among lines, zones and approaches)"});
    v.field("from", from, {.unit = "m", .doc = "first end x y of the line"});
    v.field("to", to, {.unit = "m", .doc = "second end x y of the line"});
    v.field("heading_deg", heading_deg,
            {.unit = "deg",
             .min = -360.0,
             .max = 360.0,
             .doc = "direction of travel that is counted, counter-clockwise from the frame's x axis"});
  }
};

struct TrafficZone {
  enum class Kind { kLane, kStopArea, kCrosswalk, kCarriageway };
  std::string name;
  Kind kind = Kind::kLane;
  std::vector<std::array<double, 2>> vertices;  // [m] either orientation
  bool directed = false;                        // a lane with a direction of travel (wrong-way events)
  double heading_deg = 0.0;                     // [deg] the lane's direction of travel

  // A lane with a direction also counts as carriageway for pedestrians.
  bool carriageway() const noexcept { return kind == Kind::kCarriageway || kind == Kind::kLane || kind == Kind::kStopArea; }

  template <class V> void visit(V& v) {
    v.field("name", name, {.doc = "name of the zone (unique among lines, zones and approaches)"});
    v.choice(
        "kind", kind,
        {{"lane", Kind::kLane}, {"stop_area", Kind::kStopArea}, {"crosswalk", Kind::kCrosswalk}, {"carriageway", Kind::kCarriageway}},
        {.doc = "lane, stop_area, crosswalk or carriageway (lanes and stop areas are carriageway too)"});
    v.field("vertices", vertices, {.unit = "m", .doc = "polygon vertices x y, at least 3, not self-intersecting", .polygon = true});
    v.field("directed", directed,
            {.doc = "the lane has a direction of travel (heading_deg): vehicles against it raise wrong-way events"});
    v.field("heading_deg", heading_deg,
            {.unit = "deg",
             .min = -360.0,
             .max = 360.0,
             .doc = "the lane's direction of travel, counter-clockwise from the frame's x axis (with directed)"});
  }
};

// A turning movement: tracks whose first origin zone is `origin` and that
// then enter `destination`.
struct Approach {
  std::string name;
  std::string origin;
  std::string destination;

  template <class V> void visit(V& v) {
    v.field("name", name, {.doc = "name of the movement (unique among lines, zones and approaches)"});
    v.field("origin", origin, {.doc = "zone the movement comes from (a zone's name)"});
    v.field("destination", destination, {.doc = "zone the movement goes to (a zone's name)"});
  }
};

inline constexpr std::size_t kMaxTrafficZones = 64;  // zones; and lines, each
inline constexpr std::size_t kMaxTrafficIntervals = 4;
inline constexpr std::size_t kMaxPetCells = 400000;  // the PET grid over the zones' extent

struct TrafficConfig {
  TrafficFrame frame = TrafficFrame::kBase;
  std::vector<double> intervals_s{60.0, 900.0};  // [s] statistics periods, aligned to the clock
  std::vector<CountLine> lines;
  std::vector<TrafficZone> zones;
  std::vector<Approach> approaches;
  int max_tracks = 512;                // tracks followed at once (preallocated)
  int max_speed_samples = 2000;        // speed samples per zone, class and interval (preallocated)
  double pet_threshold_s = 1.5;        // [s]
  double pet_cell = 1.0;               // [m] ground cell of the PET grid
  double pet_min_angle_deg = 30.0;     // [deg] paths closer in direction than this follow each other
  double ttc_threshold_s = 1.5;        // [s]
  double ttc_min_closing_speed = 1.5;  // [m/s] pairs moving relative to each other slower than this make no TTC
  // A TTC event needs the pair below ttc_threshold_s in this many consecutive
  // frames: one frame's velocity error (a car half seen under the pole) makes
  // no near miss. 1 = the first frame.
  int ttc_min_frames = 3;
  double min_speed = 0.5;              // [m/s] parties slower than this raise no PET and no TTC
  double wrong_way_speed = 2.0;        // [m/s] speed against the lane's direction
  double wrong_way_duration_s = 0.5;   // [s]
  double pedestrian_duration_s = 0.5;  // [s]
  double event_repeat_s = 5.0;         // [s] the same pair and kind is reported once within this
  double event_min_age_s = 0.3;        // [s] a track takes part in PET and TTC once followed this long
  double queue_speed = 1.5;            // [m/s] a vehicle slower than this can be queued
  double queue_gap = 8.0;              // [m] largest space in a queue (stop line -> first front, rear -> next front)

  bool enabled() const noexcept { return !lines.empty() || !zones.empty(); }

  template <class V> void visit(V& v) {
    v.choice("frame", frame, {{"base", TrafficFrame::kBase}, {"map", TrafficFrame::kMap}},
             {.doc = "frame of the lines and zones: base (sensor's ground frame) or map (east, north at georef's origin)"});
    v.field("intervals_s", intervals_s,
            {.unit = "s", .min = 1.0, .max = 86400.0, .doc = "statistics periods, aligned to the clock (1 to 4 of them)"});
    v.list("lines", lines, "count lines");
    v.list("zones", zones, "polygon zones: lanes, stop areas, crosswalks, carriageway");
    v.list("approaches", approaches, "turning movements: origin zone -> destination zone");
    v.field("max_tracks", max_tracks, {.min = 16, .max = 8192, .doc = "tracks followed at once (memory reserved at start)"});
    v.field("max_speed_samples", max_speed_samples,
            {.min = 10, .max = 100000, .doc = "speed samples kept per zone, class and interval (memory reserved at start)"});
    v.field("pet_threshold_s", pet_threshold_s,
            {.unit = "s", .min = 0.1, .max = 10.0, .doc = "post-encroachment times below this are events"});
    v.field("pet_cell", pet_cell, {.unit = "m", .min = 0.2, .max = 5.0, .doc = "ground cell of the post-encroachment grid"});
    v.field("pet_min_angle_deg", pet_min_angle_deg,
            {.unit = "deg",
             .min = 0.0,
             .max = 180.0,
             .doc = "two tracks whose directions differ by less than this follow each other (no PET)"});
    v.field("ttc_threshold_s", ttc_threshold_s,
            {.unit = "s", .min = 0.1, .max = 10.0, .doc = "times to collision below this are events"});
    v.field("ttc_min_frames", ttc_min_frames,
            {.unit = "frames",
             .min = 1,
             .max = 50,
             .doc = "consecutive frames a pair's time to collision stays below ttc_threshold_s before it is an event"});
    v.field("ttc_min_closing_speed", ttc_min_closing_speed,
            {.unit = "m/s",
             .min = 0.0,
             .max = 20.0,
             .doc = "two tracks whose relative speed is below this make no TTC (the jitter of standing or parked tracks)"});
    v.field(
        "min_speed", min_speed,
        {.unit = "m/s", .min = 0.0, .max = 20.0, .doc = "a party slower than this raises no PET and no TTC (both standing: none)"});
    v.field(
        "wrong_way_speed", wrong_way_speed,
        {.unit = "m/s", .min = 0.1, .max = 50.0, .doc = "speed against a directed lane above which a vehicle drives the wrong way"});
    v.field("wrong_way_duration_s", wrong_way_duration_s,
            {.unit = "s", .min = 0.0, .max = 10.0, .doc = "how long a vehicle drives the wrong way before the event"});
    v.field("pedestrian_duration_s", pedestrian_duration_s,
            {.unit = "s",
             .min = 0.0,
             .max = 10.0,
             .doc = "how long a pedestrian is on the carriageway outside a crosswalk before the event"});
    v.field("event_min_age_s", event_min_age_s,
            {.unit = "s",
             .min = 0.0,
             .max = 10.0,
             .doc = "a track takes part in PET and TTC events once the stage has followed it this long (its first velocities are "
                    "unsettled)"});
    v.field("queue_speed", queue_speed,
            {.unit = "m/s",
             .min = 0.1,
             .max = 10.0,
             .doc = "a vehicle slower than this in a stop area or directed lane can be part of its queue"});
    v.field("queue_gap", queue_gap,
            {.unit = "m",
             .min = 0.5,
             .max = 50.0,
             .doc = "largest space in a queue: from the stop line to the first vehicle's front, and from a queued vehicle's rear "
                    "to the next one's front"});
    v.field(
        "event_repeat_s", event_repeat_s,
        {.unit = "s", .min = 0.0, .max = 3600.0, .doc = "the same kind of event for the same parties is reported once within this"});
  }

  // Cross-field checks: (key path below this section, message) pairs.
  void validate(std::vector<std::pair<std::string, std::string>>& errors) const;
};

}  // namespace rt
