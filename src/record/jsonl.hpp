// The JSON-lines recording of object lists: one line per frame.
//
// Schema (README, "Recorded output"):
//   {"sensor_id": str, "frame": n, "stamp": s, "latency_ms": ms,
//    "objects": [{"id", "class", "class_probs": [6], "existence",
//                 "x","y","z","l","w","h","yaw","vx","vy","yaw_rate",
//                 "l_std","w_std","h_std","age","points","map_x","map_y","lat","lon"}]}
// Positions/velocities in the base frame [m, m/s], yaw [rad], stamp = sensor
// time of the frame [s since epoch]. class_probs in the order pedestrian,
// cyclist, motorcycle, car, truck, other.
#pragma once

#include <cstdio>
#include <string>

#include "core/object_list.hpp"
#include "traffic/traffic_measures.hpp"

namespace rt {

// Appends one JSON line (with '\n') for `list` to `out`. Formats with snprintf
// into the caller's buffer, so a reused buffer does not allocate once warm.
void append_json_line(const ObjectList& list, const std::string& sensor_id, double latency_ms, std::string& out);

// The traffic recording (docs/traffic.md), one line per closed interval of a
// zone and one per event:
//   {"zone_stats": {"sensor_id", "zone", "kind", "frame", "interval_s", "start", "end",
//                   "frames", "occupied_frames", "occupancy", "queue_mean_m", "queue_max_m",
//                   "queue_mean_vehicles", "queue_max_vehicles", "headways", "headway_mean_s",
//                   "headway_min_s", "gap_mean_s", "gap_min_s",
//                   "classes": {"<class>": {"count", "count_against", "speed_samples",
//                                           "mean_speed", "p85_speed"}, ...}}}
//   {"event": {"sensor_id", "seq", "kind", "stamp", "zone", "frame", "x", "y", "value",
//              "first": {"id", "class", "x", "y", "vx", "vy", "yaw", "l", "w", "stamp"},
//              "second": {...} or null}}
// Times in s since epoch, speeds in m/s, positions in the zones' frame [m].
void append_zone_stats_json(const ZoneStats& s, const std::string& sensor_id, const char* frame, std::string& out);
void append_event_json(const TrafficEvent& e, std::uint64_t seq, const std::string& sensor_id, const char* frame, std::string& out);
// The traffic recording beside an object-list recording: "x.jsonl" -> "x.traffic.jsonl".
std::string traffic_recording_path(const std::string& objects_path);

// Writes lines to a file. A failed write (disk full, I/O error) stops the
// recording and keeps the reason in error(); the caller goes on tracking.
class JsonlRecorder {
 public:
  // Throws std::runtime_error if the file cannot be opened.
  explicit JsonlRecorder(const std::string& path);
  ~JsonlRecorder();
  JsonlRecorder(const JsonlRecorder&) = delete;
  JsonlRecorder& operator=(const JsonlRecorder&) = delete;

  // Returns false once recording has stopped.
  bool write(const ObjectList& list, const std::string& sensor_id, double latency_ms) noexcept;
  // Writes ready lines (each ending in '\n').
  bool write_text(const std::string& lines) noexcept;
  bool ok() const noexcept { return file_ != nullptr; }
  const std::string& error() const noexcept { return error_; }
  std::uint64_t lines() const noexcept { return lines_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::string line_;
  std::string error_;
  std::uint64_t lines_ = 0;
};

}  // namespace rt
