// The traffic stage: turns the confirmed tracks of each published object
// list into what traffic engineers measure (docs/traffic.md).
//
//   counts per line and class        a track counts once per line and direction
//   turning movements per approach   a track's first origin zone -> the destination it enters
//   speeds per zone and class        mean and 85th percentile over the interval
//   occupancy per zone               share of frames with a track's centre inside
//   queues per stop area and lane    stopped vehicles from the front edge back [m, vehicles]
//   headways and gaps per line       between successive vehicles counted [s]
//   events, the frame they are found wrong way, pedestrian on the carriageway, PET, TTC
//
// Fed once per frame on the tracking thread. Everything is reserved in the
// constructor: step() allocates nothing.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/object_list.hpp"
#include "core/polygon.hpp"
#include "traffic/traffic_config.hpp"

namespace rt {

// What the statistics are about.
enum class StatsKind : std::uint8_t { kLine = 0, kZone = 1, kApproach = 2 };
const char* stats_kind_name(StatsKind k) noexcept;  // "line", "zone", "approach"

// One zone's (line's, approach's) measures over one closed interval.
struct ZoneStats {
  StatsKind kind = StatsKind::kZone;
  std::uint16_t index = 0;  // into TrafficConfig::lines, zones or approaches
  const char* name = "";    // that entry's name (lives as long as the TrafficMeasures)
  double interval_s = 0.0;
  std::int64_t start_ns = 0;  // interval start, aligned to interval_s (UNIX epoch)
  std::int64_t end_ns = 0;
  std::uint32_t frames = 0;           // frames seen in the interval
  std::uint32_t occupied_frames = 0;  // of those, with a track inside (zones)
  double occupancy = 0.0;             // occupied_frames / frames
  // lines: crossings in the line's direction; zones: tracks entering; approaches: movements
  std::array<std::uint32_t, kNumClasses> count{};
  std::array<std::uint32_t, kNumClasses> count_against{};  // lines: crossings the other way
  // lines: speed at the crossing; zones: a track's mean speed over its visit [m/s]
  std::array<std::uint32_t, kNumClasses> speed_samples{};
  std::array<double, kNumClasses> mean_speed{};
  std::array<double, kNumClasses> p85_speed{};
  // Stop areas and directed lanes: the queue from the zone's front edge back,
  // averaged over the interval's frames and at its longest.
  double queue_mean_m = 0.0;
  double queue_max_m = 0.0;
  double queue_mean_vehicles = 0.0;
  std::uint32_t queue_max_vehicles = 0;
  // Lines: successive vehicles counted in the line's direction. Headway: front
  // crossing to front crossing; gap: the first one's rear to the next one's front [s].
  std::uint32_t headways = 0;
  double headway_mean_s = 0.0;
  double headway_min_s = 0.0;
  double gap_mean_s = 0.0;
  double gap_min_s = 0.0;
};

enum class EventKind : std::uint8_t { kPet = 0, kTtc = 1, kWrongWay = 2, kPedestrianOnCarriageway = 3 };
const char* event_name(EventKind k) noexcept;

// A party of an event as it was when the event was found (in the traffic frame).
struct TrackSnapshot {
  std::uint32_t id = 0;
  ObjectClass object_class = ObjectClass::kOther;
  double x = 0.0, y = 0.0;           // [m]
  double vx = 0.0, vy = 0.0;         // [m/s]
  double yaw = 0.0;                  // [rad]
  double length = 0.0, width = 0.0;  // [m]
  std::int64_t stamp_ns = 0;         // when the snapshot was taken
};

struct TrafficEvent {
  EventKind kind = EventKind::kPet;
  std::int64_t stamp_ns = 0;
  int zone = -1;  // index into TrafficConfig::zones of the place, -1 none
  const char* zone_name = "";
  double x = 0.0, y = 0.0;  // [m] the place: conflict cell, predicted contact, the track
  // PET, TTC: [s]; wrong way: speed against the lane [m/s]; pedestrian: time on the carriageway [s]
  double value = 0.0;
  TrackSnapshot a;
  TrackSnapshot b;  // the second party (PET, TTC); id 0 otherwise
  bool has_b = false;
};

struct TrafficStepStats {
  std::uint32_t tracks = 0;           // confirmed tracks seen
  std::uint32_t tracks_dropped = 0;   // beyond max_tracks (not followed)
  std::uint32_t events_dropped = 0;   // beyond the per-frame event buffer
  std::uint32_t samples_dropped = 0;  // speed samples beyond max_speed_samples
};

class TrafficMeasures {
 public:
  explicit TrafficMeasures(const TrafficConfig& config);
  ~TrafficMeasures();
  TrafficMeasures(const TrafficMeasures&) = delete;
  TrafficMeasures& operator=(const TrafficMeasures&) = delete;

  bool enabled() const noexcept { return config_.enabled(); }
  // One published list; its sensor_stamp_ns is the frame time. Tentative
  // objects are ignored. Afterwards stats() holds the intervals this frame
  // closed and events() the events found in it.
  void step(const ObjectList& list);
  // Closes the open intervals now (end of a recording); stats() holds them.
  void flush();

  const std::vector<ZoneStats>& stats() const noexcept { return stats_out_; }
  const std::vector<TrafficEvent>& events() const noexcept { return events_out_; }
  const TrafficStepStats& step_stats() const noexcept { return step_stats_; }
  // The open interval of intervals_s[i] so far: its counts (count,
  // count_against, frames, occupied_frames) are up to date; its means are not
  // taken yet. Empty before the first step.
  const std::vector<ZoneStats>& open_stats(std::size_t i) const noexcept;
  const TrafficConfig& config() const noexcept { return config_; }

  static constexpr std::size_t kMaxEventsPerFrame = 256;

 private:
  struct Track;
  struct Bin;
  struct Cell {
    std::uint32_t id = 0;  // 0: free
    ObjectClass object_class = ObjectClass::kOther;
    bool moving = false;
    std::int64_t written_ns = 0;  // frame that wrote it
    std::int64_t leave_ns = 0;    // when the writer's rear passes the cell centre
    double heading = 0.0;         // of the writer's motion
    TrackSnapshot snapshot;
  };
  struct PairMemory {
    std::uint32_t a = 0, b = 0;
    EventKind kind = EventKind::kPet;
    std::int64_t last_ns = 0;
  };
  // Pairs whose time to collision is below the threshold, with how many
  // consecutive frames it has been (TrafficConfig::ttc_min_frames).
  struct TtcRun {
    std::uint32_t a = 0, b = 0;
    std::uint64_t last_frame = 0;  // 0: free
    int frames = 0;
  };
  // The run of pair (a, b) after this frame's TTC below the threshold.
  int ttc_run(std::uint32_t a, std::uint32_t b);

  Track* find_or_add(std::uint32_t id);
  void rebuild_index();
  void update_track(Track& t, const TrackedObject& o, std::int64_t now);
  void end_visit(Track& t, std::size_t zone);
  void add_speed_sample(std::size_t stat, ObjectClass c, double speed);
  bool young(const Track& t, std::int64_t now) const noexcept;
  void pet_cells(Track& t, std::int64_t now, double dt);
  void ttc_pairs(std::int64_t now);
  bool seen_pair(std::uint32_t a, std::uint32_t b, EventKind kind, std::int64_t now);
  void emit(const TrafficEvent& e);
  void emit_single(EventKind kind, const Track& t, int zone, double value, std::int64_t now);
  void count_crossing(std::size_t line, const Track& t, double px, double py, std::int64_t now);
  void measure_queues();
  void roll_bins(std::int64_t now);
  void close_bin(std::size_t interval, std::int64_t end_ns);
  int zone_at(double x, double y) const noexcept;

  TrafficConfig config_;
  std::size_t n_lines_ = 0, n_zones_ = 0, n_approaches_ = 0, n_stats_ = 0;
  // Per zone: unit heading, bounding box.
  std::vector<std::array<double, 2>> zone_dir_;
  std::vector<std::array<double, 4>> zone_box_;
  std::vector<std::array<double, 2>> line_dir_;
  std::vector<std::array<int, 2>> approach_ends_;  // origin, destination zone
  std::uint64_t queue_mask_ = 0;                   // zones with a queue (stop areas, directed lanes)
  std::vector<double> zone_front_;                 // per zone: its front edge along its heading [m]
  struct QueueEntry {
    std::uint32_t zone = 0;
    double front = 0.0, rear = 0.0;  // along the zone's heading [m]
  };
  std::vector<QueueEntry> queue_scratch_;  // capacity 4 max_tracks
  struct LineLast {
    bool valid = false;
    std::int64_t front_ns = 0, rear_ns = 0;  // the last counted vehicle's crossings
  };
  std::vector<LineLast> line_last_;
  struct TtcBody {  // a track as the TTC search sees it (this frame)
    double x = 0.0, y = 0.0, vx = 0.0, vy = 0.0;
    double reach = 0.0;   // [m] travel within the horizon + half its length and width
    double radius = 0.0;  // [m] of its circles
    double bound = 0.0;   // [m] radius of a circle around all of them
    std::array<std::array<double, 2>, 3> c{};
    int n = 1;               // circles
    std::uint32_t slot = 0;  // in tracks_
    bool moving = false, pedestrian = false;
  };
  std::vector<TtcBody> bodies_;                         // capacity max_tracks
  std::vector<std::pair<double, std::uint32_t>> by_x_;  // (x, index into bodies_), sorted
  std::uint64_t origin_mask_ = 0;                       // zones that are some approach's origin

  std::vector<Track> tracks_;        // capacity max_tracks
  std::vector<std::int32_t> index_;  // open addressing id -> tracks_ slot
  std::size_t index_mask_ = 0;
  std::vector<Bin> bins_;       // one per interval
  std::vector<float> samples_;  // [interval][stat][class][max_speed_samples]
  std::vector<float> scratch_;
  std::vector<Cell> grid_;
  double grid_x0_ = 0.0, grid_y0_ = 0.0;
  int grid_nx_ = 0, grid_ny_ = 0;
  std::vector<PairMemory> pairs_;
  std::vector<TtcRun> ttc_runs_;  // fixed size: the oldest run gives way
  std::size_t next_pair_ = 0;
  std::vector<ZoneStats> stats_out_;
  std::vector<TrafficEvent> events_out_;
  TrafficStepStats step_stats_;
  std::int64_t last_ns_ = 0;
  std::uint64_t frame_ = 0;
};

}  // namespace rt
