// The tracking stage: object points in the base frame -> tracked object list.
// Paper, figure "overview": predict -> detect (cluster, merge, fit) ->
// associate -> update (state, dimension, existence, class) -> initiate -> delete.
//
// Time rule (Tracker::step): the filter never sees dt < 0. A frame stamped
// earlier than the previous one (time went backwards) or more than
// TrackingConfig::max_dt after it drops every track and starts afresh
// (stats.time_resets counts it); a frame with the same stamp is processed
// without a prediction (dt = 0).
//
// Rolling shutter: each detection carries its points' mean time after the
// stamp (PointCloud::t_offset_ns); an associated measurement is moved back to
// the frame stamp with the track's predicted velocity, so the object list is
// valid at stamp_ns.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/diagnostics.hpp"
#include "core/object_list.hpp"
#include "core/point_cloud.hpp"
#include "core/view_limits.hpp"
#include "detect/detection_config.hpp"
#include "detect/detector.hpp"
#include "track/classifier.hpp"
#include "track/dimension_estimator.hpp"
#include "track/existence.hpp"
#include "track/hungarian.hpp"
#include "track/kalman_filter.hpp"
#include "track/tracking_config.hpp"

namespace rt {

struct TrackerStats {
  std::uint32_t clusters = 0;
  std::uint32_t detections = 0;
  std::uint32_t tracks = 0;
  std::uint32_t confirmed = 0;  // tracks confirmed (tracking.confirm_existence), within tracks
  std::uint32_t births = 0;
  std::uint32_t reidentified = 0;  // boxes that took back a lost track (tracking.reid_*), not births
  std::uint32_t deletions = 0;
  std::uint32_t associated_box = 0;        // by box intersection (A_a)
  std::uint32_t associated_hungarian = 0;  // by the gated optimal assignment (A_b)
  std::uint32_t huge_clusters = 0;
  std::uint32_t births_refused = 0;                         // occluded area or track capacity full
  std::uint32_t births_suppressed = 0;                      // unassociated box overlapping a track (a fragment)
  std::uint32_t duplicates = 0;                             // tracks deleted as fragments of another track (within deletions)
  std::uint32_t time_resets = 0;                            // time went backwards or jumped beyond max_dt
  std::uint32_t heading_corrections = 0;                    // heading snapped to the velocity's quadrant
  std::array<std::uint32_t, kNumMeasurementCases> cases{};  // the measurement model's named cases this frame
};

class Tracker {
 public:
  static constexpr std::size_t kDefaultMaxPoints = 131072;

  // `max_points`: the largest object cloud expected per frame (sizes the detector's scratch).
  // `view`: what the sensor sees (core/view_limits.hpp); it bounds fragment
  // joining (the mounting height) and tells cut box ends from real ones.
  // Default: unknown (no end is cut, no height bound).
  Tracker(const DetectionConfig& detection, const TrackingConfig& tracking, std::size_t max_points = kDefaultMaxPoints,
          const ViewLimits& view = {});
  // Keeps the tracks (max_tracks and the dimension grid layout apply to new tracks only).
  void reconfigure(const DetectionConfig& detection, const TrackingConfig& tracking);
  void set_view(const ViewLimits& view) noexcept;
  // Drops every track (used when sensor time jumps).
  void reset() noexcept;
  // Processes one frame stamped `stamp_ns` [ns]; fills out.objects (base frame fields)
  // with the tracks whose existence is at least TrackingConfig::publish_min_existence.
  // out.objects is reserved to max_tracks on the first call, then never grows.
  void step(const PointCloud& object_points, std::int64_t stamp_ns, ObjectList& out, TrackerStats& stats) noexcept;

  // Directions of travel learned from traffic (tracking.learned_lanes); the
  // owner configures it with the mounting and saves / loads it.
  LearnedLanes& learned_lanes() noexcept { return learned_lanes_; }
  // The mounting the learned directions belong to (a changed one discards them).
  void set_mounting(const MountingConfig& mounting);
  const LearnedLanes& learned_lanes() const noexcept { return learned_lanes_; }
  // The background returns above the ground of the next step's frame (base
  // frame x, y, height above the ground; Preprocessor::process's
  // `background`), or nullptr (none: no track is held). Kept by pointer: it
  // must outlive the step.
  void set_background(const PointCloud* points) noexcept { background_ = points; }
  // A track held by the background (a parked vehicle that became part of
  // it), kept across restarts with the learned model (track/held_tracks.hpp).
  struct HeldTrack {
    double x = 0.0, y = 0.0, yaw = 0.0;  // base frame [m], [rad]
    double l = 0.0, w = 0.0, h = 0.0;    // [m]
    ClassVector cls{};                   // smoothed class probabilities
  };
  // The tracks held by the background in the last step.
  void held_tracks(std::vector<HeldTrack>& out) const;
  // Tracks to start with on the next step (a restart with a saved model):
  // each is kept when the background holds it (or a detection updates it)
  // in that step, and dropped otherwise.
  void restore_held(const std::vector<HeldTrack>& held) { restore_ = held; }

  // The detections of the last step (for diagnostics, tests and the viewer).
  const std::vector<Detection>& detections() const noexcept { return detections_; }

 private:
  struct Track {
    std::uint32_t id = 0;
    State6 x = State6::Zero();
    Cov6 P = Cov6::Identity();
    std::array<DimensionGrid, 3> dims{};
    double z = 0.0;
    TrackHistory history;
    ClassVector cls{};
    ClassVector cls_smoothed{};
    double existence = 0.5;
    double evidence = 0.0;   // [log-odds] existence from evidence (tracking.evidence_*)
    bool confirmed = false;  // tracking.confirm_existence reached once
    double birth_t = 0.0;
    double last_update_t = 0.0;
    std::uint32_t age_frames = 0;
    std::uint32_t assoc_frames = 0;
    std::uint32_t num_points = 0;
    std::uint32_t lane_cell = LearnedLanes::kNoCell;  // the learned-lanes cell it voted in last
    bool cylinder = false;                            // its last detection was a cylinder (a road user on foot)
    double heading_out = 0.0;                         // [rad] the heading published (Tracker::publish_heading)
    bool associated = false;
    double meas_aspect = 0.0;           // of the last measured box
    double meas_l = 0.0, meas_w = 0.0;  // [m] sides of the last measured box, l along the heading
    double seen_l = 0.0, seen_w = 0.0;  // [m] the longest sides measured so far (a cut box's lower bound)
    double meas_volume = 0.0;           // [m^3]
    bool heading_from_motion = false;   // the velocity has set the heading once (lanes no longer do)
    bool length_cut = false;            // the last measurement's length was cut by the view (a lower bound)
    bool length_whole_seen = false;     // measured once with neither end beyond the edge of the view
    double prior_length = 0.0;          // [m] the last measurement's length completed from the class prior (0: not)
    double prior_dir = 0.0;             // that length's hidden end: +1 or -1 along the heading
    std::uint32_t reversed_frames = 0;  // consecutive frames of a velocity against that heading
    bool held = false;                  // held by the background in the last step (tracking.background_hold)
    std::uint32_t held_points = 0;      // background returns in its box when last held without a detection
  };

  // The stages of step(), in order (paper, figure "overview").
  // The time rule (see the top): sets dt [s], returns the frame's time [s] since the first.
  double advance_time(std::int64_t stamp_ns, double& dt, TrackerStats& stats) noexcept;
  void predict_tracks(double dt, double now) noexcept;                         // every track to `now`; their boxes as hints
  void detect(const PointCloud& object_points, TrackerStats& stats) noexcept;  // cluster, merge (A_a), fit
  void associate(TrackerStats& stats) noexcept;                    // A_a from the merging, then the gated Hungarian (A_b)
  void update_tracks(double now, TrackerStats& stats) noexcept;    // measure and update the associated tracks
  void delete_tracks(double now, TrackerStats& stats) noexcept;    // unobserved beyond t_delete, left the view, duplicates
  void initiate_tracks(double now, TrackerStats& stats) noexcept;  // births and re-identifications
  void publish(double now, ObjectList& out, TrackerStats& stats) const noexcept;

  void predict(Track& t, double dt, double now) const noexcept;
  // What a detection measures of a track (the measurement model): the box
  // fed to the filter, in the track's quadrant, anchored at its seen ends
  // where an end is cut by the view or a neighbour is merged in.
  struct Measurement {
    Box2 box;                               // the box the filter sees (centre anchored at the seen ends)
    double yaw = 0.0;                       // [rad] the heading measured
    bool with_yaw = true;                   // false: the heading is not measured (a slow cylinder)
    double r_yaw = 0.0;                     // [rad] its noise
    std::array<bool, 2> cut{false, false};  // l, w: an end cut by the view (the side is a lower bound)
    bool length_view_cut = false;           // an end of the length beyond the edge of the view
    double prior_length = 0.0;              // [m] the length completed from the class prior (0: not)
    double prior_dir = 0.0;                 // its hidden end: +1 or -1 along the heading
    double shift_x = 0.0, shift_y = 0.0;    // [m] the state's move to the completed length before the update
    bool merged = false;                    // the length has a neighbour merged in
    bool moving = true;                     // the track is not known to stand
    double grow_x = 0.0, grow_y = 0.0;      // [m] the state's move into a cut side after the update
  };
  Measurement measure(const Track& t, const Detection& d) const noexcept;
  // The expected length [m] of t's object given at least `at_least` of it
  // (detection d, its box b turned to the track): the class prior's
  // (tracking.cut_length_from_class).
  double class_length(const Track& t, const Detection& d, const Box2& b, double at_least) const noexcept;
  // The filter, dimension, evidence and heading updates with that measurement.
  void update(Track& t, const Detection& d, const Measurement& m, TrackerStats& stats) noexcept;
  // The heading published: the state's, but for a road user on foot the
  // direction of its trusted velocity above tracking.walking_heading_speed,
  // kept while it stands (a cylinder's fit has no heading of its own).
  void publish_heading(Track& t) const noexcept;
  // The direction of travel at (x, y) [rad]: a configured lane's, else a
  // learned one (tracking.learned_lanes). ..._along: the nearest within
  // tracking.lane_reach whose direction runs along `axis`.
  bool travel_direction(double x, double y, double& heading) const noexcept;
  bool travel_direction_along(double x, double y, double axis, double& heading) const noexcept;
  void align_heading(Track& t, bool cylinder, TrackerStats& stats) const noexcept;
  void align_static_box(Track& t, TrackerStats& stats) const noexcept;
  void orient_unmoved(Track& t, bool cylinder, TrackerStats& stats) const noexcept;
  enum class EndCut : std::uint8_t { kNone, kSampling, kView };  // a sparsely sampled end; one beyond the edge of the view
  EndCut end_cut(const Box2& b, double height, int axis, int sign, bool sparse_counts) const noexcept;
  void refresh(Track& t, double now) noexcept;
  // The log-odds a detection with these box sides [m] and returns adds (tracking.evidence_*).
  double evidence_of(double l, double w, double h, std::uint32_t num_points) const noexcept;
  void confirm(Track& t) const noexcept;
  void birth(const Detection& d, double now) noexcept;
  // Keeps a deleted track for re-identification (tracking.reid_*).
  void remember(const Track& t, double now) noexcept;
  // A lost track whose predicted box holds `d` takes it back: predicted,
  // updated and returned to tracks_. False if none does.
  bool revive(const Detection& d, double now, TrackerStats& stats) noexcept;
  bool overlaps_track(const Box2& b) const noexcept;
  // The largest box t's class admits (tracking.class_gate_sigma): the longer
  // and the shorter side [m]; unbounded unless t is a confident pedestrian or cyclist.
  struct SizeLimit {
    double longer = std::numeric_limits<double>::infinity();
    double shorter = std::numeric_limits<double>::infinity();
    bool admits(const Detection& d) const noexcept;
  };
  SizeLimit size_limit(const Track& t) const noexcept;
  Box2 box_of(const Track& t) const noexcept;
  // The part of box b (a box of t) that can show points: without what a
  // length completed from the class prior adds beyond the view.
  static Box2 seen_box(Box2 b, const Track& t) noexcept;
  bool standing(const Track& t) const noexcept;     // velocity trusted, below tracking.heading_align_speed
  bool out_of_view(const Track& t) const noexcept;  // no part of its box is in the sensor's view
  void mark_duplicates() noexcept;
  void write(const Track& t, double now, TrackedObject& o) const noexcept;
  DimensionModel dim_model(int i) const noexcept;
  // A track that the background holds (tracking.background_hold), without a
  // detection or with `d` a fragment smaller than the background in its box:
  // kept where it stands as if observed, counted as background_held. False:
  // not held (`d`, if any, updates it).
  bool hold_in_background(Track& t, const Detection* d, double now, TrackerStats& stats) const noexcept;
  void adopt_restored(double now) noexcept;

  DetectionConfig detection_;
  TrackingConfig tracking_;
  ViewLimits view_;
  Detector detector_;
  std::vector<Track> tracks_;
  struct LostTrack {
    Track track;
    double state_t = 0.0;  // [s] the time its state was predicted to (its deletion)
  };
  std::vector<LostTrack> lost_;  // deleted tracks that may be re-identified (capacity max_tracks)
  std::vector<TrackHint> hints_;
  std::vector<Detection> detections_;
  LearnedLanes learned_lanes_;
  MountingConfig learned_lanes_mounting_;
  std::vector<std::int32_t> det_track_;  // detection -> track index, -1 = none
  std::vector<std::int32_t> track_det_;  // track -> detection index, -1 = none
  std::vector<std::uint8_t> duplicate_;  // per track: 1 = fragment of another track, deleted
  std::vector<std::size_t> rows_, cols_;
  std::vector<double> cost_;
  std::vector<int> row_to_col_;
  HungarianSolver hungarian_;
  const PointCloud* background_ = nullptr;
  std::vector<HeldTrack> restore_;
  std::uint32_t next_id_ = 1;
  bool have_stamp_ = false;
  std::int64_t t0_ns_ = 0;
  std::int64_t last_ns_ = 0;
};

}  // namespace rt
