// The daemon's whole configuration: one struct per stage, aggregated here.
// Parsed and validated once at start (and on SIGHUP) by config_loader.hpp.
#pragma once

#include <set>
#include <string>

#include "core/config_fields.hpp"
#include "core/mounting.hpp"
#include "core/view_limits.hpp"
#include "detect/detection_config.hpp"
#include "geo/georef_config.hpp"
#include "ingest/source_config.hpp"
#include "preprocess/preprocess_config.hpp"
#include "track/tracking_config.hpp"
#include "traffic/traffic_config.hpp"

namespace rt {

struct NodeConfig {
  std::string id = "roadside-node-1";  // DDS key of everything this node publishes

  template <class V> void visit(V& v) { v.field("id", id, {.doc = "sensor node id, the key of its DDS samples"}); }
};

// What a stage does when the next one falls behind.
enum class Shedding { kFreshest, kNone };

// The two-stage pipeline between ingest and publication.
struct PipelineConfig {
  Shedding shedding = Shedding::kFreshest;  // freshest: newest frame wins; none: wait (replays)
  double deadline_ms = 100.0;               // [ms] sensor time -> published list; 10 Hz sensor: 100 ms
  int ring_slots = 4;                       // preallocated frame buffers per ring (power of two)
  int max_points = 0;                       // points per frame the buffers are sized for; 0 = the source's maximum
  double no_data_timeout_s = 1.0;           // [s] no packet for this long: sensor state "no data"
  // Real-time scheduling of the three pipeline threads (SCHED_FIFO at this
  // priority, 1-99; 0 = the normal scheduler). On a node that also runs other
  // work (updates, log shipping) it keeps that work from delaying a frame
  // past its deadline. Needs CAP_SYS_NICE or RLIMIT_RTPRIO (systemd:
  // LimitRTPRIO=, or CPUSchedulingPolicy=fifo in the unit instead); when it
  // is refused the daemon says so and runs on the normal scheduler.
  int realtime_priority = 0;
  bool fault_switches = false;  // test only: SIGUSR1 toggles a stall of the tracking stage

  template <class V> void visit(V& v) {
    v.choice("shedding", shedding, {{"freshest", Shedding::kFreshest}, {"none", Shedding::kNone}},
             {.doc = "freshest: a stage behind takes the newest frame and sheds older ones (counted); none: the producer waits, "
                     "no frame is lost"});
    v.field("deadline_ms", deadline_ms,
            {.unit = "ms", .min = 1.0, .max = 10000.0, .doc = "end-to-end deadline per frame", .live = true});
    v.field("ring_slots", ring_slots, {.min = 2, .max = 64, .doc = "frame buffers per ring (rounded up to a power of two)"});
    v.field("max_points", max_points,
            {.min = 0,
             .max = 5000000,
             .doc = "largest frame the buffers hold (0 = the source's maximum: beams x columns x returns); extra points are "
                    "dropped and counted"});
    v.field("no_data_timeout_s", no_data_timeout_s,
            {.unit = "s", .min = 0.05, .max = 3600.0, .doc = "silence after which the sensor state is 'no data'", .live = true});
    v.field("realtime_priority", realtime_priority,
            {.min = 0, .max = 99, .doc = "SCHED_FIFO priority of the pipeline threads (0 = normal scheduling)"});
    v.field("fault_switches", fault_switches,
            {.doc = "TEST ONLY: SIGUSR1 toggles a stall of the tracking stage (its heartbeat stops)"});
  }
};

// DDS Security (OMG DDS Security 1.1 builtin plugins of Cyclone DDS).
// All empty = security off. Paths are plain file paths.
struct DdsSecurityConfig {
  std::string identity_ca;
  std::string identity_certificate;
  std::string identity_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;

  bool enabled() const noexcept { return !identity_ca.empty(); }

  template <class V> void visit(V& v) {
    v.field("identity_ca", identity_ca, {.doc = "identity CA certificate (PEM)"});
    v.field("identity_certificate", identity_certificate, {.doc = "this node's identity certificate (PEM)"});
    v.field("identity_key", identity_key, {.doc = "this node's private key (PEM)"});
    v.field("permissions_ca", permissions_ca, {.doc = "permissions CA certificate (PEM)"});
    v.field("governance", governance, {.doc = "signed governance document (S/MIME)"});
    v.field("permissions", permissions, {.doc = "signed permissions document (S/MIME)"});
  }
};

struct DdsConfig {
  int domain_id = 0;
  std::string objects_topic = "roadside_objects";
  std::string diagnostics_topic = "roadside_diagnostics";
  std::string points_topic = "roadside_debug_points";
  std::string zone_stats_topic = "roadside_zone_stats";
  std::string events_topic = "roadside_events";
  bool publish_points = false;        // DEBUG: publish raw points (base frame); off = no raw data leaves the node
  double diagnostics_period_s = 1.0;  // [s]
  DdsSecurityConfig security;

  template <class V> void visit(V& v) {
    v.field("domain_id", domain_id, {.min = 0, .max = 232, .doc = "DDS domain id"});
    v.field("objects_topic", objects_topic, {.doc = "topic of the object lists"});
    v.field("diagnostics_topic", diagnostics_topic, {.doc = "topic of the diagnostics"});
    v.field("points_topic", points_topic, {.doc = "topic of the debug point clouds"});
    v.field("zone_stats_topic", zone_stats_topic,
            {.doc = "topic of the traffic statistics per zone and interval (docs/traffic.md)"});
    v.field("events_topic", events_topic, {.doc = "topic of the traffic safety events (docs/traffic.md)"});
    v.field("publish_points", publish_points,
            {.doc = "DEBUG: publish every frame's raw points; keep false in the field (privacy)"});
    v.field("diagnostics_period_s", diagnostics_period_s,
            {.unit = "s", .min = 0.05, .max = 3600.0, .doc = "diagnostics period (also sent on every state change)", .live = true});
    v.section("security", security, "DDS Security; all empty = off");
  }
};

struct OutputConfig {
  std::string jsonl;  // record every published object list to this JSON-lines file; empty = off

  template <class V> void visit(V& v) {
    v.field("jsonl", jsonl, {.doc = "JSON-lines recording of every published object list; empty = off"});
  }
};

struct LogConfig {
  std::string level = "info";
  double rate_limit_s = 5.0;  // [s] a per-frame warning of one kind is logged at most once per period

  template <class V> void visit(V& v) {
    v.field("level", level, {.doc = "trace, debug, info, warn, error", .live = true});
    v.field("rate_limit_s", rate_limit_s,
            {.unit = "s", .min = 0.0, .max = 3600.0, .doc = "minimum interval between repeated per-frame warnings", .live = true});
  }
};

struct DaemonConfig {
  NodeConfig node;
  SourceConfig source;
  MountingConfig mounting;
  GeorefConfig georef;
  PreprocessConfig preprocess;
  DetectionConfig detection;
  TrackingConfig tracking;
  TrafficConfig traffic;
  PipelineConfig pipeline;
  DdsConfig dds;
  OutputConfig output;
  LogConfig log;
  // Not a key: the key paths the file or --set gave a value (the rest hold
  // their defaults), so values worked out at start (the view, from the
  // sensor's metadata) fill only what the user left open.
  std::set<std::string> given;

  template <class V> void visit(V& v) {
    v.section("node", node, "identity of the sensor node");
    v.section("source", source, "where the lidar frames come from");
    v.section("mounting", mounting, "pose of the sensor above the base frame");
    v.section("georef", georef, "position of the node on the earth");
    v.section("preprocess", preprocess, "point cloud preprocessing");
    v.section("detection", detection, "clustering and box fitting");
    v.section("tracking", tracking, "association, filters and track management");
    v.section("traffic", traffic, "traffic measures: count lines, zones, approaches and safety events");
    v.section("pipeline", pipeline, "threads, rings and deadline");
    v.section("dds", dds, "DDS publication");
    v.section("output", output, "recording");
    v.section("log", log, "logging");
  }
};

// What the sensor sees, from the mounting and the preprocessing limits.
inline ViewLimits view_limits(const DaemonConfig& c) {
  const PreprocessConfig& p = c.preprocess;
  ViewLimits v = make_view_limits(c.mounting, p.min_range, p.max_range, p.fov_deg, p.min_elevation_deg, p.max_elevation_deg,
                                  p.beam_spacing_deg);
  for (const CropBox& b : p.static_boxes) v.occluders.push_back({b.min[0], b.min[1], b.max[0], b.max[1]});
  return v;
}

}  // namespace rt
