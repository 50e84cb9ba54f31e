// Configuration of the detector (paper, section "Object Detection").
#pragma once

#include "core/config_fields.hpp"

namespace rt {

struct DetectionConfig {
  // [m] clustering distance (inclusive). 0.5 m in the ground plane (measured
  // over the scenario library, tools/accuracy.py: 0.35 m leaves the sparse
  // far faces of vehicles in pieces, 0.7 m and more merge neighbours);
  // pedestrians walking side by side are still ~0.5 m apart at the shoulders.
  double cluster_tolerance = 0.5;
  // Weight of the height difference in the clustering distance. 0 (the
  // project's choice) clusters in the ground plane (BEV): roadside objects are
  // separated on the ground, while the rings on a far object are more than the
  // tolerance apart in z (e1r: 0.7° between beams is 0.35 m at 29 m), so 3D
  // clustering (1) cuts a far truck into a stack of slices.
  double cluster_z_weight = 0.0;  // [1] 0 = BEV, 1 = 3D Euclidean
  int min_cluster_points = 5;     // [points] smaller clusters are noise (after the 0.1 m voxel grid)
  // Huge clusters (a bus beside the pole): the project's choice is to KEEP them
  // whole (dropping or splitting a real vehicle loses or duplicates a track).
  // Only the box fit is bounded: a cluster above this size is fitted on an
  // evenly strided subsample of this many points; the box extents still come
  // from every point. drop_huge_clusters = true restores PCL's behaviour.
  int max_cluster_points = 20000;  // [points]
  bool drop_huge_clusters = false;
  int fit_max_points = 120;  // [points] cap of points fed to the L-shape search (a car at 10 m has ~400 after the voxel grid)
  // Merging (paper: all clusters inside a predicted box become one cluster).
  // A cluster belongs to a predicted box when its centroid lies inside the box
  // grown by this margin on every side (a margin, because the prediction is
  // one frame old and boxes under-estimate size).
  double merge_margin = 0.3;  // [m]
  // A fragment (a group with at most a quarter of the track's points: a roof
  // line or a side's column beyond the predicted box) merges when it comes
  // within this of either end of the track's reach (the predicted box, at
  // least as long as its last measurement): a vehicle coming into view grows
  // along its length faster than its size estimate, and its far end would
  // be born as a track of its own. Across the track nothing is added.
  double fragment_merge_margin = 1.0;  // [m]
  // A whole group in line with a moving track (see Detector::detect) merges
  // when it comes within this of either end of the track's reach.
  double in_line_merge_margin = 1.0;  // [m]
  // ... when it has at most this many times the track's last points: a
  // vehicle coming toward the sensor gains points every frame (a truck's body
  // that comes apart from its rear for a frame has more than the track had),
  // while a car a pedestrian walks up to has ten times as many.
  double in_line_max_points_ratio = 1.5;
  // Sharing (the project's addition): a group containing the predicted
  // centres of two or more pedestrian tracks at least this far apart is
  // shared out among them, each point to the nearest centre (people walking
  // side by side cluster together). 0 = off: the nearest track takes it all.
  double split_min_separation = 0.4;  // [m]
  // Two claimants moving alike (speed and velocity difference against this)
  // one behind the other along their motion are one body (a cyclist tracked
  // twice): no sharing, the group goes to one track as usual.
  double split_same_motion = 0.5;  // [m/s]
  // Sharing between boxes (the project's addition): a group with at least
  // share_min_points inside each of two or more settled tracks' predicted
  // boxes (grown by merge_margin), boxes that do not overlap each other, is
  // shared out point by point, each point to the box it lies deepest in (a
  // cyclist crossing 0.4 m in front of a turning car: one cluster, whose
  // centroid gave it all to the cyclist's track). 0 = off.
  int share_min_points = 10;
  // Fragment joining (the project's addition; the paper has none). Seen from
  // a pole, a far vehicle's roof is hit by beams metres apart on the ground
  // (a truck roof at 25 m, e1r: ~3 m), so ground-plane clustering gives one
  // thin line cluster per beam, each standing still while the vehicle moves
  // under it. A cluster whose LOWEST point is at least fragment_min_z above
  // the ground (nothing below it: a roof line, not an object) joins the
  // cluster in front of it (nearer to the sensor, overlapping in bearing,
  // reaching up to within fragment_z_tolerance of its bottom) across a ground
  // gap of at most 1.5 times the spacing of two adjacent beams on a horizontal
  // surface at its height (from the mounting height and
  // preprocess.beam_spacing_deg), and never more than fragment_max_gap.
  // A pedestrian (points down to the ground) never joins; a tree crown above
  // a pedestrian does not reach down to the head. 0 switches joining off.
  double fragment_min_z = 1.0;        // [m]
  double fragment_z_tolerance = 0.3;  // [m]
  double fragment_max_gap = 5.0;      // [m]
  // A roof line beside a side column: at the range limit a vehicle shows its
  // face, the last beam on its roof, and one column down its side seen at a
  // grazing angle; the column holds the roof line down to the ground, so the
  // pair is no elevated fragment by its lowest point, and it stands still
  // while the vehicle moves under it. Such a cluster also joins the cluster
  // in front of it (as above, with the bottom of its points above
  // fragment_min_z as its bottom) when its points below fragment_min_z lie
  // within side_column_width across the line of sight (one column), its
  // points above span at least side_roof_width across it (a roof; a
  // pedestrian whose legs are hidden but for one column has shoulders
  // narrower than that), and the cluster in front is a face turned to the
  // sensor, its points at most side_support_depth deep along the line of
  // sight (a whole vehicle in front is another vehicle). 0 = off.
  double side_column_width = 0.1;   // [m]
  double side_roof_width = 1.0;     // [m]
  double side_support_depth = 0.4;  // [m]
  // A standing vehicle seen from a pole is often two clusters: its roof rows
  // lie a beam spacing apart (1.2 m on a car roof at 19 m) and its side is
  // hidden by the car parked next to it. A group in line with a standing
  // track (not a pedestrian), within standing_join_gap of its box along its
  // axis, joins it when the two together are at most standing_join_length
  // long (one car; two queued cars are longer). The tracker deletes the
  // smaller of two standing tracks that stand so (README, "Births and
  // fragments").
  double standing_join_gap = 1.2;     // [m] 0 = off
  double standing_join_length = 5.5;  // [m]
  // A standing track with a settled size (not a pedestrian) keeps only what
  // lies within carve_margin of its box: the rest of its group becomes a
  // detection of its own (a pedestrian passing a parked truck closer than
  // cluster_tolerance would otherwise grow the truck's box and vanish into
  // it). A standing vehicle (classed car, truck or motorcycle) also keeps the
  // points inside its box when they fell into another track's group (a car
  // manoeuvring into the slot beside it). 0 = off.
  double carve_margin = 0.25;  // [m]
  // A cluster whose ground footprint is at most radial_line_width across the
  // line of sight and at least radial_line_length (and 3 times its width)
  // along it is a radial line (Detection::radial_line). 0 = off.
  double radial_line_width = 0.25;  // [m]
  double radial_line_length = 0.5;  // [m]
  // L-shape fitting (Zhang et al. 2017, closeness criterion).
  double lshape_step_deg = 1.0;   // [deg] angular step of the search
  int lshape_coarse_factor = 4;   // coarse-to-fine: first pass at 4 steps, then the step around the best (1 = exhaustive)
  double delta_theta_deg = 15.0;  // [deg] Δθ_detection: search θ_track ± Δθ for associated clusters
  double closeness_d0 = 0.01;     // [m] d0 of the closeness criterion (Zhang et al., Alg. 4)
  // Cylinder fitting for pedestrians and small clusters.
  // 0.7 m: a pedestrian's xy bounding box (<= 0.63 m square at any yaw) is
  // below it, a cyclist seen from the side (1.7 x 0.5 m) is above it.
  double d_min = 0.7;  // [m] square-equivalent circle diameter below which a cylinder is fitted
  // People walking together (the measurement model's "group of people"
  // case, detect/person_split.hpp): a cluster as tall as a person and wider
  // than one, not merged into a vehicle's box, whose points fall apart at
  // this finer ground-plane gap into parts that are each one person (at most
  // person_max_width wide and person_min_across across the line of sight, top between person_min_height and
  // person_max_height, bottom below person_max_bottom) is one detection per
  // person. 0.25 m: half the clustering tolerance, more than the 0.1 m voxel
  // grid's spacing on one body.
  double person_split_tolerance = 0.25;  // [m] 0 = off
  double person_max_width = 1.0;         // [m]
  double person_min_across = 0.2;        // [m] narrower across the line of sight: a column of a side, not a person
  double person_min_height = 1.2;        // [m]
  double person_max_height = 2.2;        // [m]
  double person_max_bottom = 0.5;        // [m]

  template <class V> void visit(V& v) {
    v.field("cluster_tolerance", cluster_tolerance,
            {.unit = "m",
             .min = 0.05,
             .max = 5.0,
             .doc = "Euclidean clustering tolerance (in the ground plane unless cluster_z_weight > 0)",
             .live = true});
    v.field("cluster_z_weight", cluster_z_weight,
            {.min = 0.0,
             .max = 1.0,
             .doc = "weight of the height difference in the clustering distance (0 = ground plane, 1 = 3D)",
             .live = true});
    v.field("min_cluster_points", min_cluster_points, {.min = 1, .max = 1e6, .doc = "smallest cluster kept", .live = true});
    v.field("max_cluster_points", max_cluster_points,
            {.min = 1,
             .max = 1e7,
             .doc = "clusters above this size are huge: kept whole (box fit on a subsample) unless drop_huge_clusters",
             .live = true});
    v.field("drop_huge_clusters", drop_huge_clusters,
            {.doc = "drop clusters above max_cluster_points instead of keeping them", .live = true});
    v.field("fit_max_points", fit_max_points,
            {.min = 10, .max = 1e6, .doc = "points fed to the L-shape search at most (strided subsample)", .live = true});
    v.field(
        "fragment_merge_margin", fragment_merge_margin,
        {.unit = "m",
         .min = 0.0,
         .max = 5.0,
         .doc =
             "a fragment merges when within this of either end of a track's reach (its box, at least its last measured length)",
         .live = true});
    v.field("in_line_merge_margin", in_line_merge_margin,
            {.unit = "m",
             .min = 0.0,
             .max = 5.0,
             .doc = "a group in line with a moving track merges when within this of either end of its reach",
             .live = true});
    v.field("in_line_max_points_ratio", in_line_max_points_ratio,
            {.min = 0.0,
             .max = 100.0,
             .doc = "a group in line with a moving track joins it only with at most this many times the track's last points",
             .live = true});
    v.field(
        "merge_margin", merge_margin,
        {.unit = "m", .min = 0.0, .max = 3.0, .doc = "margin around a predicted box inside which clusters are merged", .live = true});
    v.field("split_min_separation", split_min_separation,
            {.unit = "m",
             .min = 0.0,
             .max = 5.0,
             .doc = "a group holding the predicted centres of several pedestrian tracks this far apart is shared out among them, "
                    "point by point (0 = off)",
             .live = true});
    v.field("share_min_points", share_min_points,
            {.unit = "points",
             .min = 0,
             .max = 100000,
             .doc = "a group with this many points inside each of two or more settled, non-overlapping predicted boxes is shared "
                    "out among them, each point to the box it lies deepest in (0 = off)",
             .live = true});
    v.field("split_same_motion", split_same_motion,
            {.unit = "m/s",
             .min = 0.0,
             .max = 10.0,
             .doc = "claimants moving alike within this, one behind the other, are one body and do not share",
             .live = true});
    v.field("fragment_min_z", fragment_min_z,
            {.unit = "m",
             .min = 0.0,
             .max = 10.0,
             .doc = "a cluster whose lowest point is this high is an elevated fragment (roof line) and joins the cluster in "
                    "front of it; 0 = off",
             .live = true});
    v.field("fragment_z_tolerance", fragment_z_tolerance,
            {.unit = "m",
             .min = 0.0,
             .max = 5.0,
             .doc = "the cluster in front must reach up to the fragment's bottom less this",
             .live = true});
    v.field("carve_margin", carve_margin,
            {.unit = "m",
             .min = 0.0,
             .max = 5.0,
             .doc = "a standing vehicle owns the points within this of its settled box, and only those: the rest of its group "
                    "becomes a detection of its own (0 = off)",
             .live = true});
    v.field(
        "standing_join_gap", standing_join_gap,
        {.unit = "m",
         .min = 0.0,
         .max = 5.0,
         .doc =
             "a group in line with a standing track within this of its box joins it (two parts of one parked vehicle); 0 = off",
         .live = true});
    v.field("standing_join_length", standing_join_length,
            {.unit = "m",
             .min = 0.0,
             .max = 30.0,
             .doc = "longest track and group together that still join as one standing vehicle",
             .live = true});
    v.field("side_column_width", side_column_width,
            {.unit = "m",
             .min = 0.0,
             .max = 1.0,
             .doc = "a cluster whose points below fragment_min_z are one column this narrow across the line of sight, beside a "
                    "roof line, joins the face in front of it like an elevated fragment (0 = off)",
             .live = true});
    v.field("side_roof_width", side_roof_width,
            {.unit = "m",
             .min = 0.0,
             .max = 10.0,
             .doc = "... when its points above fragment_min_z span at least this across the line of sight",
             .live = true});
    v.field("side_support_depth", side_support_depth,
            {.unit = "m",
             .min = 0.0,
             .max = 5.0,
             .doc = "... and the cluster in front is at most this deep along the line of sight (a face turned to the sensor)",
             .live = true});
    v.field("fragment_max_gap", fragment_max_gap,
            {.unit = "m", .min = 0.0, .max = 20.0, .doc = "largest ground gap a fragment joins across", .live = true});
    v.field("radial_line_width", radial_line_width,
            {.unit = "m",
             .min = 0.0,
             .max = 2.0,
             .doc = "a footprint at most this wide across the line of sight (and long along it) is a radial line: no detection "
                    "on its own (0 = off)",
             .live = true});
    v.field("radial_line_length", radial_line_length,
            {.unit = "m", .min = 0.0, .max = 20.0, .doc = "shortest radial line", .live = true});
    v.field("lshape_step_deg", lshape_step_deg,
            {.unit = "deg", .min = 0.1, .max = 10.0, .doc = "angular step of the L-shape search", .live = true});
    v.field("lshape_coarse_factor", lshape_coarse_factor,
            {.min = 1, .max = 30, .doc = "coarse-to-fine factor of the L-shape search (1 = exhaustive)", .live = true});
    v.field("delta_theta_deg", delta_theta_deg,
            {.unit = "deg", .min = 0.0, .max = 44.0, .doc = "L-shape search half-window around the track's heading", .live = true});
    v.field("closeness_d0", closeness_d0,
            {.unit = "m", .min = 1e-4, .max = 1.0, .doc = "minimum distance d0 of the closeness criterion", .live = true});
    v.field("person_split_tolerance", person_split_tolerance,
            {.unit = "m",
             .min = 0.0,
             .max = 2.0,
             .doc = "a person-tall cluster that falls apart at this ground-plane gap into parts that are each one person is one "
                    "detection per person (0 = off)",
             .live = true});
    v.field("person_max_width", person_max_width,
            {.unit = "m", .min = 0.1, .max = 5.0, .doc = "widest footprint side of one person", .live = true});
    v.field("person_min_across", person_min_across,
            {.unit = "m",
             .min = 0.0,
             .max = 5.0,
             .doc = "a person is at least this wide across the line of sight (a side's column is narrower)",
             .live = true});
    v.field("person_min_height", person_min_height,
            {.unit = "m", .min = 0.0, .max = 5.0, .doc = "lowest top of one person above the ground", .live = true});
    v.field("person_max_height", person_max_height,
            {.unit = "m", .min = 0.0, .max = 5.0, .doc = "highest top of one person above the ground", .live = true});
    v.field("person_max_bottom", person_max_bottom,
            {.unit = "m", .min = 0.0, .max = 5.0, .doc = "a person's lowest point is at most this high", .live = true});
    v.field(
        "d_min", d_min,
        {.unit = "m", .min = 0.0, .max = 5.0, .doc = "square-equivalent diameter below which a cylinder is fitted", .live = true});
  }
};

}  // namespace rt
