// The detector (paper, section "Object Detection"): Euclidean clustering,
// merging of the clusters inside each predicted track box (association
// matrix A_a), and a box per (merged) cluster by L-shape or cylinder fitting.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/point_cloud.hpp"
#include "core/view_limits.hpp"
#include "detect/box_fitting.hpp"
#include "detect/detection_config.hpp"
#include "detect/euclidean_clusterer.hpp"
#include "detect/person_split.hpp"

namespace rt {

// A track's predicted box, as the detector needs it.
struct TrackHint {
  Box2 box;                      // predicted centre, heading, estimated l and w
  bool cylinder = false;         // the track is classed pedestrian: fit a cylinder
  std::uint32_t num_points = 0;  // points of the track's last detection (tells a fragment from an object)
  Box2 reach;                    // the box at least as large as the last measured one (fragments merge against it)
  bool moving = false;           // the track's velocity is trusted and above tracking.heading_align_speed
  bool standing = false;         // the track's velocity is trusted and below tracking.heading_align_speed
  double vx = 0.0, vy = 0.0;     // [m/s] the track's velocity estimate
  bool settled = false;          // length and width settled (box = the estimate, not a young grid's)
  bool vehicle = false;          // classed car, truck or motorcycle
};

struct Detection {
  Box2 box;               // base frame; for cylinders l = w = diameter
  double height = 0.0;    // [m] highest point above the ground (boxes stand on z = 0)
  bool cylinder = false;  // cylinder model: the yaw carries no information
  bool huge = false;      // above max_cluster_points (fitted on a subsample)
  // A thin line along the line of sight: one column of a vehicle's side seen
  // at a grazing angle (the rings hit it metres apart, so it is a cluster of
  // its own, and it stays put while the vehicle moves along). No object has
  // that footprint: it may join a track's box but is no detection alone.
  bool radial_line = false;
  // Points carved off a standing vehicle's detection (Detector::carve): they
  // may update another track (a pedestrian passing it) but start none (they
  // may be the vehicle's own, beyond a box that is still growing).
  bool carved = false;
  std::int32_t track = -1;  // index into the hints when merged into a predicted box (A_a), else -1
  std::uint32_t num_points = 0;
  std::uint32_t num_clusters = 0;  // clusters merged into this detection
  double t_offset_s = 0.0;         // mean point time after the frame stamp [s] (rolling shutter)
};

struct DetectorStats {
  std::uint32_t clusters = 0;
  std::uint32_t huge_clusters = 0;
  std::uint32_t dropped_huge = 0;
  std::uint32_t merged = 0;  // detections made by merging into a predicted box
  std::uint32_t shared = 0;  // detections with a share of a group claimed by several pedestrian tracks
  std::uint32_t detections = 0;
  std::uint32_t person_groups = 0;  // clusters split into one detection per person (detect/person_split.hpp)
};

class Detector {
 public:
  // `view` (mounting height, beam spacing) bounds the gap over which an
  // elevated fragment joins the cluster in front of it; default: unknown.
  Detector(const DetectionConfig& config, std::size_t max_points, std::size_t max_detections, const ViewLimits& view = {});
  void reconfigure(const DetectionConfig& config);
  void set_view(const ViewLimits& view) noexcept { view_ = view; }
  // `out` is cleared and filled; it holds at most max_detections (capacity reserved here).
  void detect(const PointCloud& pts, const std::vector<TrackHint>& hints, std::vector<Detection>& out,
              DetectorStats& stats) noexcept;
  const EuclideanClusterer& clusterer() const noexcept { return clusterer_; }

 private:
  // Per cluster: what merging and fragment joining need.
  struct ClusterInfo {
    double cx = 0, cy = 0;                 // centroid [m]
    float x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // ground-plane extent [m]
    float z0 = 0, z1 = 0;                  // lowest and highest point [m]
    float z0_high = 0;                     // lowest point at or above fragment_min_z [m] (z1 when none)
    double low_across = 0,
           high_across = 0;  // spread across the line of sight of the points below / at or above fragment_min_z [m]
    double depth = 0;        // spread of the points along the line of sight [m]
    double r_near = 0;       // ground range of the extent's nearest point [m]
    double bearing = 0, b_lo = 0, b_hi = 0;  // centroid bearing, extent's bearings relative to it [rad]
    std::uint32_t n = 0;
    bool usable = true;  // finite
    bool huge = false;   // above max_cluster_points
  };

  void summarise(const PointCloud& pts) noexcept;
  void join_fragments() noexcept;
  void unite(std::uint32_t a, std::uint32_t b) noexcept;
  double join_gap_limit(const ClusterInfo& f, float bottom) const noexcept;
  bool joins(const ClusterInfo& g, const Box2& extent, const TrackHint& hint) const noexcept;
  std::uint32_t root(std::uint32_t c) noexcept;
  bool one_body(const TrackHint& a, const TrackHint& b) const noexcept;
  void claim_shared_groups(const std::vector<TrackHint>& hints) noexcept;
  void claim_by_boxes(const PointCloud& pts, const std::vector<TrackHint>& hints) noexcept;
  void carve(const PointCloud& pts, const TrackHint& hint, const ClusterInfo& group, std::size_t start) noexcept;
  bool carves(const TrackHint& hint) const noexcept;  // keeps only what its box covers
  bool holds(const TrackHint& hint) const noexcept;   // ... and takes what its box covers from other groups
  void hold_points(const PointCloud& pts, const std::vector<TrackHint>& hints) noexcept;
  void add_unheld_points(std::uint32_t c) noexcept;
  void add_claimed_share(const PointCloud& pts, const std::vector<TrackHint>& hints, std::size_t h) noexcept;
  // Fits a box to points_ (num_clusters: how many clusters they came from).
  void fit(const PointCloud& pts, const TrackHint* hint, std::uint32_t num_clusters, Detection& det) noexcept;
  // Appends points_ as one detection for `track` (-1: none), or one per
  // person when they are a group of people (the part nearest the hint's
  // predicted centre keeps the track). Returns the detections appended.
  std::size_t emit(const PointCloud& pts, const TrackHint* hint, std::int32_t track, std::uint32_t members,
                   std::vector<Detection>& out, DetectorStats& stats) noexcept;

  DetectionConfig config_;
  EuclideanClusterer clusterer_;
  std::size_t max_detections_;
  ViewLimits view_;
  std::vector<ClusterInfo> info_;                // per cluster; at a group's root, the group's
  std::vector<std::uint32_t> parent_;            // cluster -> its group's root (fragment joining)
  std::vector<std::int32_t> owner_;              // per group root: hint owning it, -1 = none, -2 = no box, -3 = shared by claims
  std::vector<std::int32_t> group_head_, next_;  // per group root: linked list of its clusters
  std::vector<std::int32_t> head_, hint_next_;   // per hint: linked list of its clusters
  std::vector<std::uint32_t> points_;            // point ids of the detection being fitted
  std::vector<std::uint32_t> carved_;            // points of a standing track's detection beyond its box
  std::vector<std::int32_t> held_by_;            // per point: the standing vehicle (hint) whose box holds it, -1 = none
  std::vector<std::int32_t> held_head_, held_next_;  // per hint / per point: linked list of held points
  std::vector<std::uint32_t> holders_;               // hints whose boxes hold their points
  std::vector<std::int32_t> claim_;                  // per hint: the group it shares out with other claimants, -1 = none
  std::vector<std::uint8_t> claim_box_;  // per hint: 1 = its claim is shared by boxes (claim_by_boxes), 0 = by centres
  std::vector<std::uint32_t> claims_;    // per group root: how many hints claim it
  std::vector<std::uint32_t> rivals_;    // the boxes claim_by_boxes finds a group reaching into
  // A predicted box grown by a margin, ready to score a point against it.
  struct BoxFrame {
    BoxFrame(const Box2& b, double m) noexcept;
    // How deep the point lies in the box: below 1 inside, the larger of its
    // two box-frame coordinates over the half side.
    double depth(double px, double py) const noexcept;
    double distance2(double px, double py) const noexcept;  // squared, to the centre
    double x, y, c, s, inv_hl, inv_hw;
  };
  std::vector<BoxFrame> rival_frames_;  // the claimants' boxes of the group being shared, this one's first
  std::vector<float> gx_, gy_, sx_, sy_;
  PersonSplitter splitter_;
  std::vector<std::uint32_t> group_points_;  // the group being split into people
};

}  // namespace rt
