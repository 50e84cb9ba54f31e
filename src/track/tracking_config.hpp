// Configuration of the tracker (paper, sections "Association" to "Object management").
// Defaults are the paper's where it gives a value; every other choice is
// explained beside its field.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/config_fields.hpp"
#include "track/learned_lanes.hpp"

namespace rt {

// Normal prior of one class's length and width (paper, section "Classification").
struct ClassPrior {
  double length_mean = 1.0;  // [m]
  double length_std = 0.2;   // [m]
  double width_mean = 0.6;   // [m]
  double width_std = 0.2;    // [m]
  double max_speed = 100.0;  // [m/s] speeds well above this make the class unlikely (project's addition)
  // [m/s] while the length is hidden (moving along the line of sight), speeds
  // well below this make the class unlikely (project's addition; 0 = none)
  double min_speed = 0.0;
  double height_mean = 1.5;  // [m] (project's addition: a pole sees every top)
  double height_std = 0.3;   // [m]

  template <class V> void visit(V& v) {
    v.field("length_mean", length_mean, {.unit = "m", .min = 0.0, .max = 50.0, .doc = "mean length of the class"});
    v.field("length_std", length_std, {.unit = "m", .min = 0.01, .max = 20.0, .doc = "standard deviation of the length"});
    v.field("width_mean", width_mean, {.unit = "m", .min = 0.0, .max = 10.0, .doc = "mean width of the class"});
    v.field("width_std", width_std, {.unit = "m", .min = 0.01, .max = 5.0, .doc = "standard deviation of the width"});
    v.field("height_mean", height_mean, {.unit = "m", .min = 0.0, .max = 10.0, .doc = "mean height of the class"});
    v.field("height_std", height_std, {.unit = "m", .min = 0.01, .max = 5.0, .doc = "standard deviation of the height"});
    v.field("max_speed", max_speed,
            {.unit = "m/s", .min = 0.0, .max = 200.0, .doc = "speed above which the class fades out (soft, 0.5 m/s logistic)"});
    v.field("min_speed", min_speed,
            {.unit = "m/s",
             .min = 0.0,
             .max = 200.0,
             .doc = "while the length is hidden (moving along the line of sight): speed below which the class fades out (soft, "
                    "0.5 m/s logistic; 0 = none)"});
  }
};

// A polygon of the static visibility map (paper, section "Object management").
struct MapArea {
  enum class Kind { kVisible, kOccluded };
  Kind kind = Kind::kVisible;
  std::vector<std::array<double, 2>> vertices;  // [m] base frame, x y, either orientation

  template <class V> void visit(V& v) {
    v.choice("kind", kind, {{"visible", Kind::kVisible}, {"occluded", Kind::kOccluded}},
             {.doc = "statically visible or occluded area"});
    v.field("vertices", vertices, {.unit = "m", .doc = "polygon vertices x y in the base frame"});
  }
};

// A lane of the site's road map: a polygon and the direction traffic takes in
// it (paper, future work: "HD-map orientation priors"). A box that has not
// shown its heading by its motion takes the one of its four headings closest
// to the lane's; motion, once trusted, overrides it (a car reversing).
struct Lane {
  std::vector<std::array<double, 2>> vertices;  // [m] base frame, x y, either orientation
  double heading_deg = 0.0;                     // [deg] base frame, counter-clockwise from x

  template <class V> void visit(V& v) {
    v.field("vertices", vertices, {.unit = "m", .doc = "polygon vertices x y in the base frame"});
    v.field("heading_deg", heading_deg,
            {.unit = "deg",
             .min = -360.0,
             .max = 360.0,
             .doc = "direction of travel in the lane, counter-clockwise from the base x axis"});
  }
};

struct TrackingConfig {
  // --- Association.
  // [m] c_max: gate on the Euclidean centre distance (the paper leaves it
  // open). 4 m: a young track has v = 0 (14 m/s is 1.4 m a frame) and the
  // centre of a partly seen vehicle shifts by up to half its length while
  // its box grows; the optimal assignment still picks the nearest pairs.
  // Measured over the scenario library (tools/accuracy.py): 2.5 m -> 4 m
  // raises MOTA 0.40 -> 0.43 and lowers ID switches 109 -> 104 per 50 tracks.
  double gate_distance = 4.0;
  // [m] ... but a young track (velocity not trusted yet, fewer than
  // heading_align_frames associations) whose box has an axis (longer than
  // 1.2 times its width) takes no detection farther than this across that
  // axis: the 4 m gate is for a young track's unknown speed along its way,
  // and a vehicle does not move sideways 2 m in a frame. A young fragment
  // hopped from a cyclist to the cars in the next lanes at 12 m/s across
  // them. 0 = off (the project's addition).
  double young_lateral_gate = 1.5;
  // A track classed a road user on foot or on a bike (smoothed probability
  // at least class_gate_min_prob) takes no box detection whose length or
  // width lies more than class_gate_sigma standard deviations above its
  // class's prior: a car arriving next to a pedestrian does not inherit the
  // pedestrian's track, class and heading; it starts its own (0 = off).
  double class_gate_sigma = 3.0;     // [1]
  double class_gate_min_prob = 0.6;  // [1]

  // --- Kalman filter (paper, section "State fusion"). W = diag(q_ax, q_ay, q_ω̇).
  double q_ax = 4.0;                 // [m^2/s^4] white acceleration noise x; σ_a = 2 m/s^2 covers urban braking
  double q_ay = 4.0;                 // [m^2/s^4]
  double q_yaw_acc = 1.0;            // [rad^2/s^4] yaw acceleration noise
  double r_pos = 0.15;               // [m] std of a box centre measurement (0.1 m voxels, L-shape noise)
  double r_yaw_deg = 6.0;            // [deg] std of an L-shape heading measurement
  double r_yaw_velocity_deg = 20.0;  // [deg] std of the heading taken from the velocity (cylinders)
  double t_history = 0.5;            // [s] window of the input estimate u (paper: "last t_history seconds"; 5 frames at 10 Hz)
  double max_input_acc = 5.0;        // [m/s^2] |a| of the estimated input is clamped (a noisy history must not launch a track)
  double max_input_yaw_acc = 2.0;    // [rad/s^2] |ω̇| clamp
  double input_min_vel_std = 0.5;    // [m/s] u is estimated only once the velocity's σ is below this
  // A track not associated in the last frame (coasting) is predicted at
  // constant velocity: the history's slope is then made of predictions, and
  // the input would feed itself (a car hidden behind a truck for 2.4 s sped
  // up from 6.7 to 7.3 m/s in its track while it kept 6.0).
  bool coast_constant_velocity = true;
  double input_deadband_acc = 1.0;      // [m/s^2] slopes below this are noise (u = 0); larger ones enter less this
  double input_deadband_yaw_acc = 0.5;  // [rad/s^2]
  double init_pos_std = 0.5;            // [m] initial covariance (paper gives none)
  double init_vel_std = 5.0;            // [m/s] v = 0 at birth, so a wide σ lets the first updates set it
  double init_yaw_std_deg = 30.0;       // [deg]
  double init_yaw_rate_std = 0.5;       // [rad/s]
  double max_dt = 2.0;                  // [s] a forward time jump above this resets the tracks (above every t_delete)

  // --- Heading (the box's 90/180 degree ambiguity).
  double heading_align_speed = 1.5;  // [m/s] above this speed the heading is snapped to the velocity's quadrant
  int heading_align_frames = 4;      // [frames] associated frames before the velocity is trusted
  // [frames] after heading_align_frames, a 90° snap (l/w swap) is still
  // allowed this long. 40 (4 s): a vehicle seen end-on (its rear, a line
  // across its motion) is born 90° off and can stay end-on for seconds;
  // 15 -> 40 lowers the library's orientation RMSE 52 -> 46 deg.
  int heading_young_frames = 40;
  double heading_square_ratio = 1.3;  // l/w below this is near-square: a 90° snap stays allowed
  // [m] a settled length above this is no vehicle's width: no 90° snap even
  // while young (a parked truck whose neighbour merges into it for a frame
  // gets a velocity that would turn it). Vehicles are at most 2.6 m wide.
  double heading_known_length = 3.0;
  double end_on_angle_deg = 30.0;  // [deg] a box side within this of the line of sight is seen end-on and does not shrink
  // [m] a box's far end whose top is sampled sparser than this (two beams'
  // hits on a surface at the box's height, preprocess.beam_spacing_deg) is
  // no evidence of where the object ends: it counts as cut by the view, and
  // the box is held by its near end (a truck roof at 27 m: ~4 m between beams).
  double end_sampling_gap = 1.0;
  // With both ends of a side cut by the view, the end within this of where
  // the prediction puts it is the real one (a truck passing under the pole).
  double end_agreement = 1.0;           // [m]
  double cylinder_heading_speed = 0.8;  // [m/s] cylinders measure the heading from the velocity above this speed
  // [m/s] a road user on foot (a cylinder fit) is published heading where its
  // trusted velocity points above this speed, and keeps that heading while it
  // stands (0 = the state's heading). On the train set the velocity's
  // direction is 22 deg RMS off the walking direction, the state's 34 deg.
  double walking_heading_speed = 0.5;

  // --- Dimension estimation (paper, section "Dimension Estimation", after Aeberhard).
  double dim_cell = 0.1;                          // [m] Δd, paper: 0.1 m
  std::array<double, 3> dim_max{20.0, 5.0, 5.0};  // [m] d_max of l, w, h
  double dim_alpha = 0.92;                        // forgetting factor α, paper: 0.92
  double dim_p_max = 0.9;                         // P_max of p_d (figure "dimension_estimation")
  double dim_p_min = 0.1;                         // P_min of p_d
  double dim_meas_std = 0.25;                     // [m] σ of a measured box side (the width of p_d's step)
  double dim_settled_std =
      0.4;  // [m] a dimension with σ below this is settled: it grows partial boxes and resists end-on shrinking
  // A box shorter than a moving track's settled length, cut by nothing in
  // the view, grows from one of its ends to that length: the far one is
  // usually short (a sparsely sampled top, its own side hiding it), so the
  // edge nearest the sensor stays. But an object passing in front hides the
  // near end (a truck overtaking a car in the next lane), and the box then
  // ran ahead of the car, faster each frame. Above end_by_prediction_speed
  // the end kept is the one that agrees with the prediction instead: the
  // prediction tells the ends apart once the track moves well more per
  // frame than the box is noisy (cars manoeuvring in a parking lot, at up
  // to ~3.5 m/s, keep the near edge: with 3 m/s a manoeuvring car's box
  // jumped to its parked neighbour's end). 0 = always the near edge.
  double end_by_prediction_speed = 5.0;  // [m/s]
  // A length that is a lower bound (its far end hidden: seen end-on while
  // moving, or cut by the view) and longer than the estimate is evidence
  // that the object is at least that long: the grid's cells below it, less
  // 2 dim_meas_std, lose their evidence against it before the update
  // (DimensionGrid::update_lower_bound), so a vehicle coming into view grows
  // with its measurement instead of lagging the forgetting factor's ~8
  // frames behind (a truck entering at 7 m/s was held 3 to 5 m short). Not
  // for cylinders (no axis), and not when a settled length would jump by
  // more than dim_lower_bound_jump: that is a neighbour merged in for a
  // frame (a queued car's roof line), not the far end coming into view
  // (the project's addition to the paper's grid).
  bool dim_lower_bound_growth = true;
  double dim_lower_bound_jump = 2.0;  // [m]
  // A box whose length (or width) exceeds the settled estimate by more than
  // dim_lower_bound_jump has a neighbour merged in (two cars one behind the
  // other, one cluster for a frame): its centre is taken from the end that
  // agrees with the prediction plus half the estimate, not from the middle
  // of both (the project's rule; a car's track was pulled 1.8 m onto the car
  // ahead and stayed there).
  bool merged_box_by_prediction = true;
  // A moving track's width cut by the view is completed with the widest box
  // seen, but not beyond the settled width by more than this (the widest
  // box may be a diagonal fit at the edge of the view).
  double cut_width_seen_margin = 0.5;  // [m]
  // A length with an end beyond the edge of the view (the range limit, the
  // field of view, the blind zone under the pole; not a sparsely sampled
  // top) that has never been seen whole is completed with the class prior:
  // the expected length of the classes (the detection's, its length a lower
  // bound, times the track's smoothed vector) given at least what is seen
  // (classifier's expected_extent). The seen end anchors the box; the
  // detector and the association use the part that can show points. A truck
  // coming into range shows 0.5 m of its 7-12 m: its box is that end plus the
  // prior, not the sliver (the measurement model's class_length case).
  bool cut_length_from_class = true;
  // Standing (velocity trusted and slow), a settled length above its
  // estimate by more than this has a neighbour merged in: a standing object
  // does not grow (0 = off). Not across the width: cars manoeuvring in the
  // parking lot would turn (orientation 1.6 against 13 deg, 4 seeds).
  double standing_growth_margin = 0.3;  // [m]

  // --- Existence (paper, section "Existence probability estimation").
  // Weights of f_N f_A f_AR f_V f_v f_ω. The paper gives none. Chosen so that
  // a steady track crosses 0.5 within a few frames while one associated in
  // 1 frame of 3 with a jumping box (vegetation) stays below 0.35: the
  // association rate (f_A, squared: see existence.cpp) carries most weight,
  // age is a small ramp (it is 1 for any long-lived track, clutter included),
  // and the box and motion stability share the rest
  // (tests/track/test_existence.cpp, test_tracker.cpp).
  std::array<double, 6> existence_weights{0.05, 0.6, 0.1, 0.1, 0.05, 0.1};
  double k_age = 0.4;       // paper: 0.4
  double n_offset = 5.0;    // [frames] paper: 5
  double t_aspect = 1.0;    // t_AR, paper: 1.0
  double t_volume = 1.0;    // [m^3] t_V, paper: 1.0
  double t_velocity = 2.0;  // [m/s] t_v, paper: 2.0
  double t_yaw_rate = 1.0;  // [rad/s] t_ω, paper: 1.0
  int history_frames = 20;  // [frames] window of f_A and of the standard deviations (2 s at 10 Hz)
  // f_A of a track younger than this is taken over this many frames, the
  // frames before its birth counting as frames without an association
  // (nothing was detected there): two associations are 2 of 10, not 2 of 2.
  // A cluster seen for a few frames (a fragment, a far object's last face
  // leaving the view) no longer starts at p_e 0.8, and a steady track still
  // crosses 0.5 in its 5th frame; 1 = the paper's fraction of the track's
  // own history (the project's choice).
  int existence_min_frames = 10;  // [frames] (1 s at 10 Hz)
  // Existence from evidence (the project's addition; existence.hpp). The
  // factors above need a history: a car seen with 200 returns is still
  // undecided in its 4th frame. Each detection adds log-odds by what it
  // shows: its returns (nothing below evidence_min_points, all of
  // evidence_gain from evidence_full_points) times how well its box fits a
  // road user's size (1 - P(other | l, w, h), the classifier's priors); a
  // frame without one while the track is in the view takes evidence_miss.
  // From evidence_prior before the first detection. The existence is the
  // larger of the two estimates, so a long consistent history still
  // confirms a sparse object, and a box that fits no road user (a tree
  // crown, a fence, a fragment) gains nothing from its returns.
  bool evidence_existence = true;
  double evidence_prior = 0.1;  // [1]
  // From the prior 0.1 (log-odds -2.2), two detections of 30 returns or
  // more and a road user's size confirm a track (-2.2 + 2 x 2.0 > 0). On
  // the train set the median object is confirmed in its 2nd frame with 20
  // or more returns, MOTA over confirmed objects 0.861, 24 confirmed false
  // tracks; a ramp of 20 to 50 points and a gain of 1.5 take 3 frames,
  // 0.847 and 21.
  int evidence_min_points = 10;   // [points]
  int evidence_full_points = 30;  // [points]
  double evidence_gain = 2.0;     // [log-odds per frame]
  double evidence_miss = 1.0;     // [log-odds per frame]
  double evidence_max = 4.0;      // [log-odds] bound either way
  // Confirmation (the project's addition): a track is confirmed once its
  // existence reaches confirm_existence, from its publish_min_associations-th
  // association on, and stays confirmed until it is deleted. The object list
  // marks each object; tentative tracks are published only with
  // publish_tentative.
  double confirm_existence = 0.5;  // [1]
  bool publish_tentative = false;

  // --- Classification (paper, section "Classification"). Length priors from
  // the figure "length_classification"; widths are the project's choice:
  // pedestrian 0.6 (shoulder breadth ~0.5 m plus arms), bicycle handlebars
  // 0.6-0.7 m, motorcycle 0.8 m, car 1.85 m (mean of current passenger cars),
  // truck 2.5 m (2.55-2.6 m legal limit in the EU/Canada). Heights, also
  // the project's choice: a pole sees the top of everything, and height is
  // what tells a truck seen in part (8 m of it) from a car: adults 1.7 m
  // (1.5-1.9), a rider on a bicycle 1.7 m, on a motorcycle 1.4 m, passenger
  // cars 1.5 m (1.4 m saloons to 1.9 m vans), trucks and buses 3.3 m (2.6 m
  // box vans to the 4 m limit).
  std::array<ClassPrior, 5> class_priors{{
      {1.0, 0.2, 0.6, 0.2, 4.0, 0.0, 1.7, 0.2},       // pedestrian (running 4 m/s)
      {1.8, 0.3, 0.65, 0.2, 15.0, 2.0, 1.7, 0.25},    // cyclist
      {2.2, 0.5, 0.8, 0.25, 60.0, 2.0, 1.4, 0.25},    // motorcycle
      {4.8, 0.74, 1.85, 0.25, 60.0, 0.0, 1.5, 0.25},  // car
      {12.0, 2.0, 2.5, 0.3, 40.0, 0.0, 3.3, 0.5},     // truck
  }};
  // "Other": a flat likelihood (a uniform density over 0..d_max) in each
  // dimension, so it wins only when the box fits no class, e.g. 7 m long.
  double other_density_scale = 1.0;  // multiplies the uniform 1/d_max density of "other"
  double class_smoothing = 0.9;      // β of the smoothed class: c_s = β c_s + (1 - β) c (≈1 s memory at 10 Hz)
  // A track moving at least hidden_length_speed within hidden_length_angle_deg
  // of the line of sight shows the sensor only its front or back: its
  // length is a lower bound (a cyclist riding toward the pole looks 0.5 m
  // long, like a pedestrian). Then the length enters the classification as
  // P(L >= l) instead of the density at l, and the class's min_speed applies
  // (the project's rule; the paper's node misclassified exactly that cyclist).
  double hidden_length_speed = 1.0;  // [m/s]
  // A track whose last measured length was cut by the view (tracker's
  // end_cut: the range limit, the field of view, the blind zone under the
  // pole, a sparsely sampled far top) is classified on P(L >= l) too (a car
  // coming out of the blind zone shows 2.3 m, a motorcycle's length).
  bool cut_length_lower_bound = true;
  double hidden_length_angle_deg = 30.0;  // [deg]

  // --- Object management.
  double t_delete_visible = 1.0;   // [s] paper: 1 s
  double t_delete_occluded = 2.0;  // [s] paper: up to 2 s
  double t_delete_outside = 0.0;   // [s] paper: 0 s outside the map (only when a map is configured)
  // A track not associated this frame whose whole box has left the sensor's
  // view (beyond the range, outside the field of view, in the blind zone
  // under the pole) is deleted at once, as outside the map: nothing can
  // update it there, and coasting it for t_delete_visible published a box
  // where no object can be seen (the project's generalisation of the
  // paper's 0 s outside the map to the view the mounting gives).
  bool delete_out_of_view = true;
  // Held by the background (the measurement model's background_held case):
  // a confirmed vehicle track standing still while at least
  // background_hold_min_points of the frame's background returns above the
  // ground lie in its box (grown by background_hold_margin) is still there,
  // now part of the learned background (a vehicle parked longer than
  // preprocess.background.learn_s or park_s): it stays alive and published
  // where it stands, whether it gets no detection or one of a part of it
  // (within its grown box), until a detection reaches out of the box (it
  // drives off) or the box holds no returns (gone).
  bool background_hold = true;
  int background_hold_min_points = 8;   // [returns]
  double background_hold_margin = 0.3;  // [m]
  // Re-identification (the project's addition): a track deleted after
  // t_delete (not one that left the view, not a duplicate) and associated in
  // at least reid_min_associations frames keeps its identity for
  // reid_max_gap after its last association. A box that would start a track,
  // whose centre lies in that track's box predicted at constant velocity and
  // grown by reid_margin + reid_margin_rate * (time since its last
  // association), and whose sides exceed the track's by no more than
  // reid_size_margin, takes back the track: its id, state, dimensions and
  // classes. An object hidden longer than t_delete (a car behind a truck, a
  // person behind a parked van) comes out under the id it went in with. The
  // deletion itself is the paper's: the track is not published while lost.
  double reid_max_gap = 4.0;       // [s] 0 = off
  int reid_min_associations = 10;  // [frames]
  double reid_margin = 1.0;        // [m]
  double reid_margin_rate = 0.5;   // [m/s]
  double reid_speed_fraction =
      0.15;                       // ... and along the heading by this fraction of the speed times that time (the speed's error)
  double reid_size_margin = 1.0;  // [m]
  std::vector<MapArea> areas;     // static map; empty = everywhere visible
  // Lanes with their direction of travel (empty = none). Outside every lane
  // a box that has not moved takes the direction of the nearest lane within
  // lane_reach that runs along its axis (within 30°: a car crossing a
  // junction, between the lanes it comes from and goes to); with none it
  // keeps the heading it was born with (the fit gives the axis, not the
  // direction: birth_away_from_sensor below; docs/site.md, "Lanes").
  std::vector<Lane> lanes;
  // Directions of travel learned from traffic, used where no lane is
  // configured (track/learned_lanes.hpp).
  LearnedLanesConfig learned_lanes;
  double lane_reach = 5.0;  // [m] 0 = only inside lanes
  // A box born with no lane to give it a direction (and not a cylinder)
  // points away from the sensor (cos(yaw - bearing) >= 0) instead of along
  // the fit's [0°, 180°) convention, whose seam at 0° is the sensor's own
  // axis: a car parked along it was born 0° or 180° by a degree of fit
  // noise. The seam moves to boxes across the line of sight. Its velocity,
  // once trusted, still sets the heading.
  bool birth_away_from_sensor = true;
  int max_tracks = 256;  // preallocated capacity; births beyond it are refused
  // An unassociated box overlapping a track's box (grown by this margin) is a
  // fragment of that object (a part the merging missed), not a new object:
  // it starts no track (the project's addition; the paper births every
  // unassociated box).
  double birth_overlap_margin = 0.0;  // [m]
  // Two moving tracks with velocities within duplicate_same_motion of each
  // other, one right behind the other (in line, their boxes at most
  // duplicate_in_line_gap apart along the motion), are the two ends of one
  // body (a bicycle's rear wheel tracked apart from its rider): the track
  // with fewer points is deleted as a duplicate (the project's addition).
  // Not when both are classed pedestrian: people walk in line closer.
  double duplicate_in_line_gap = 0.5;  // [m]; 0 = off
  double duplicate_same_motion = 0.5;  // [m/s]
  // Publication: only tracks whose existence probability is at least this are
  // written to the object list (what a traffic centre wants: confirmed
  // objects). Hidden tracks are kept, predicted and updated internally; they
  // appear as soon as their existence rises. 0 publishes every track.
  double publish_min_existence = 0.0;  // [1]
  // ... and only tracks associated in at least this many frames, their
  // birth included (the project's choice): a track in its birth frame has
  // no velocity, no class (the paper's "other", not classified yet) and an
  // undecided existence (0.5), and a cluster seen once is as often a
  // fragment as an object. From its second association on it is published,
  // 100 ms after it was first seen. 1 publishes every track from its birth.
  int publish_min_associations = 2;  // [frames]

  template <class V> void visit(V& v) {
    v.field("gate_distance", gate_distance, {.unit = "m", .min = 0.1, .max = 20.0, .doc = "association gate c_max", .live = true});
    v.field("class_gate_sigma", class_gate_sigma,
            {.min = 0.0,
             .max = 20.0,
             .doc = "a track classed pedestrian or cyclist takes no box detection longer or wider than its class's prior by "
                    "more than this many standard deviations (0 = off)",
             .live = true});
    v.field("class_gate_min_prob", class_gate_min_prob,
            {.min = 0.0, .max = 1.0, .doc = "the smoothed class probability from which class_gate_sigma applies", .live = true});
    v.field("young_lateral_gate", young_lateral_gate,
            {.unit = "m",
             .min = 0.0,
             .max = 20.0,
             .doc = "a young track with an axis takes no detection farther than this across it (0 = off)",
             .live = true});
    v.field("q_ax", q_ax,
            {.unit = "m^2/s^4", .min = 0.0, .max = 1e3, .doc = "process noise of the x acceleration (W)", .live = true});
    v.field("q_ay", q_ay,
            {.unit = "m^2/s^4", .min = 0.0, .max = 1e3, .doc = "process noise of the y acceleration (W)", .live = true});
    v.field("q_yaw_acc", q_yaw_acc,
            {.unit = "rad^2/s^4", .min = 0.0, .max = 1e3, .doc = "process noise of the yaw acceleration (W)", .live = true});
    v.field("r_pos", r_pos, {.unit = "m", .min = 0.001, .max = 10.0, .doc = "std of the measured box centre", .live = true});
    v.field("r_yaw_deg", r_yaw_deg,
            {.unit = "deg", .min = 0.01, .max = 90.0, .doc = "std of the measured box heading", .live = true});
    v.field("r_yaw_velocity_deg", r_yaw_velocity_deg,
            {.unit = "deg", .min = 0.01, .max = 90.0, .doc = "std of the heading taken from the velocity", .live = true});
    v.field("t_history", t_history,
            {.unit = "s", .min = 0.0, .max = 10.0, .doc = "history window of the acceleration input estimate", .live = true});
    v.field("max_input_acc", max_input_acc,
            {.unit = "m/s^2", .min = 0.0, .max = 20.0, .doc = "clamp of the estimated acceleration input", .live = true});
    v.field("max_input_yaw_acc", max_input_yaw_acc,
            {.unit = "rad/s^2", .min = 0.0, .max = 20.0, .doc = "clamp of the estimated yaw acceleration input", .live = true});
    v.field("coast_constant_velocity", coast_constant_velocity,
            {.doc = "a track not associated in the last frame is predicted without the acceleration input", .live = true});
    v.field(
        "input_min_vel_std", input_min_vel_std,
        {.unit = "m/s", .min = 0.0, .max = 10.0, .doc = "velocity std below which the acceleration input is estimated", .live = true});
    v.field("input_deadband_acc", input_deadband_acc,
            {.unit = "m/s^2", .min = 0.0, .max = 10.0, .doc = "dead band of the acceleration input", .live = true});
    v.field("input_deadband_yaw_acc", input_deadband_yaw_acc,
            {.unit = "rad/s^2", .min = 0.0, .max = 10.0, .doc = "dead band of the yaw acceleration input", .live = true});
    v.field("init_pos_std", init_pos_std, {.unit = "m", .min = 0.001, .max = 10.0, .doc = "initial position std", .live = true});
    v.field("init_vel_std", init_vel_std, {.unit = "m/s", .min = 0.001, .max = 50.0, .doc = "initial velocity std", .live = true});
    v.field("init_yaw_std_deg", init_yaw_std_deg,
            {.unit = "deg", .min = 0.01, .max = 180.0, .doc = "initial heading std", .live = true});
    v.field("init_yaw_rate_std", init_yaw_rate_std,
            {.unit = "rad/s", .min = 0.001, .max = 10.0, .doc = "initial yaw rate std", .live = true});
    v.field("max_dt", max_dt,
            {.unit = "s", .min = 0.01, .max = 60.0, .doc = "forward time jump that resets the tracks", .live = true});
    v.field(
        "heading_align_speed", heading_align_speed,
        {.unit = "m/s", .min = 0.0, .max = 50.0, .doc = "speed above which the heading follows the velocity's quadrant", .live = true});
    v.field(
        "heading_align_frames", heading_align_frames,
        {.unit = "frames", .min = 1, .max = 1000, .doc = "associated frames before the velocity sets the heading", .live = true});
    v.field("heading_young_frames", heading_young_frames,
            {.unit = "frames", .min = 0, .max = 1000, .doc = "frames during which a 90 deg heading snap is allowed", .live = true});
    v.field("heading_known_length", heading_known_length,
            {.unit = "m",
             .min = 0.0,
             .max = 50.0,
             .doc = "a settled length above this is no vehicle's width: no 90 deg snap even while young",
             .live = true});
    v.field("heading_square_ratio", heading_square_ratio,
            {.min = 1.0, .max = 5.0, .doc = "l/w below which a box is near-square (90 deg snap allowed)", .live = true});
    v.field(
        "end_on_angle_deg", end_on_angle_deg,
        {.unit = "deg", .min = 0.0, .max = 89.0, .doc = "angle to the line of sight within which a side is seen end-on", .live = true});
    v.field("end_agreement", end_agreement,
            {.unit = "m",
             .min = 0.0,
             .max = 10.0,
             .doc = "with both ends of a side cut by the view, the end within this of its predicted place is taken as real",
             .live = true});
    v.field("end_sampling_gap", end_sampling_gap,
            {.unit = "m",
             .min = 0.0,
             .max = 20.0,
             .doc = "a far box end sampled sparser than this counts as cut by the view (0 = never)",
             .live = true});
    v.field("walking_heading_speed", walking_heading_speed,
            {.unit = "m/s",
             .min = 0.0,
             .max = 10.0,
             .doc = "a road user on foot is published heading where its velocity points above this speed, and keeps it while "
                    "standing (0 = the state's heading)",
             .live = true});
    v.field("cylinder_heading_speed", cylinder_heading_speed,
            {.unit = "m/s",
             .min = 0.0,
             .max = 50.0,
             .doc = "speed above which cylinder fits take the heading from the velocity",
             .live = true});
    v.field("dim_cell", dim_cell, {.unit = "m", .min = 0.01, .max = 1.0, .doc = "cell size of the dimension grids", .live = false});
    v.field("dim_max", dim_max, {.unit = "m", .doc = "largest l w h of the dimension grids", .live = false});
    v.field("dim_alpha", dim_alpha, {.min = 0.0, .max = 1.0, .doc = "forgetting factor of the dimension grids", .live = true});
    v.field("dim_p_max", dim_p_max, {.min = 0.5, .max = 0.999, .doc = "P_max of the inverse sensor model", .live = true});
    v.field("dim_p_min", dim_p_min, {.min = 0.001, .max = 0.5, .doc = "P_min of the inverse sensor model", .live = true});
    v.field("dim_meas_std", dim_meas_std,
            {.unit = "m", .min = 0.01, .max = 5.0, .doc = "std of a measured box side", .live = true});
    v.field("end_by_prediction_speed", end_by_prediction_speed,
            {.unit = "m/s",
             .min = 0.0,
             .max = 100.0,
             .doc = "above this speed a short box grows from its end that agrees with the prediction, not from its edge nearest "
                    "the sensor (0 = always the near edge)",
             .live = true});
    v.field("dim_settled_std", dim_settled_std,
            {.unit = "m", .min = 0.0, .max = 10.0, .doc = "std below which a dimension estimate is settled", .live = true});
    v.field("dim_lower_bound_growth", dim_lower_bound_growth,
            {.doc = "a length that is a lower bound (end-on while moving, or cut by the view) and longer than the estimate "
                    "clears the grid's evidence against it",
             .live = true});
    v.field("dim_lower_bound_jump", dim_lower_bound_jump,
            {.unit = "m",
             .min = 0.0,
             .max = 20.0,
             .doc = "... except when a settled length would jump by more than this (a neighbour merged in)",
             .live = true});
    v.field("merged_box_by_prediction", merged_box_by_prediction,
            {.doc = "a box longer than the settled length by more than dim_lower_bound_jump (standing: standing_growth_margin) "
                    "is measured from its end that agrees with the prediction",
             .live = true});
    v.field("standing_growth_margin", standing_growth_margin,
            {.unit = "m",
             .min = 0.0,
             .max = 10.0,
             .doc = "standing, a settled length above its estimate by more than this has a neighbour merged in (0 = off)",
             .live = true});
    v.field(
        "cut_length_from_class", cut_length_from_class,
        {.doc = "a length cut by the edge of the view and never seen whole is completed with the class prior's expected length",
         .live = true});
    v.field("cut_width_seen_margin", cut_width_seen_margin,
            {.unit = "m",
             .min = 0.0,
             .max = 20.0,
             .doc = "a moving track's width cut by the view is completed with the widest box seen, but not beyond the settled "
                    "width by more than this",
             .live = true});
    v.field("existence_weights", existence_weights, {.doc = "weights of f_N f_A f_AR f_V f_v f_w (sum 1)", .live = true});
    v.field("existence_min_frames", existence_min_frames,
            {.unit = "frames",
             .min = 1,
             .max = 100,
             .doc = "f_A of a younger track is taken over this many frames, those before its birth without an association",
             .live = true});
    v.field("evidence_existence", evidence_existence,
            {.doc = "existence is also taken from the evidence of each detection (returns and a road user's size) and of each "
                    "visible miss; the larger of the two estimates",
             .live = true});
    v.field("evidence_prior", evidence_prior,
            {.min = 0.001, .max = 0.999, .doc = "existence from evidence before the first detection", .live = true});
    v.field("evidence_min_points", evidence_min_points,
            {.unit = "points", .min = 0, .max = 100000, .doc = "a detection with fewer returns adds no evidence", .live = true});
    v.field("evidence_full_points", evidence_full_points,
            {.unit = "points",
             .min = 1,
             .max = 100000,
             .doc = "a detection with this many returns adds all of evidence_gain (scaled by its size's fit)",
             .live = true});
    v.field("evidence_gain", evidence_gain,
            {.unit = "log-odds",
             .min = 0.0,
             .max = 20.0,
             .doc = "evidence of one detection with full returns and a road user's size",
             .live = true});
    v.field("evidence_miss", evidence_miss,
            {.unit = "log-odds",
             .min = 0.0,
             .max = 20.0,
             .doc = "evidence lost per frame without a detection while the track is in the view",
             .live = true});
    v.field("evidence_max", evidence_max,
            {.unit = "log-odds", .min = 0.1, .max = 50.0, .doc = "bound of the evidence either way", .live = true});
    v.field("confirm_existence", confirm_existence,
            {.min = 0.0,
             .max = 1.0,
             .doc = "a track is confirmed once its existence reaches this (from its publish_min_associations-th association), "
                    "until it is deleted",
             .live = true});
    v.field("publish_tentative", publish_tentative,
            {.doc = "also publish tracks not confirmed yet (marked tentative); false: only confirmed tracks", .live = true});
    v.field("k_age", k_age, {.min = 0.0, .max = 10.0, .doc = "slope of the age factor", .live = true});
    v.field("n_offset", n_offset, {.unit = "frames", .min = 0.0, .max = 1000.0, .doc = "offset of the age factor", .live = true});
    v.field("t_aspect", t_aspect, {.min = 1e-3, .max = 100.0, .doc = "threshold t_AR of the aspect ratio factor", .live = true});
    v.field("t_volume", t_volume,
            {.unit = "m^3", .min = 1e-3, .max = 100.0, .doc = "threshold t_V of the volume factor", .live = true});
    v.field("t_velocity", t_velocity,
            {.unit = "m/s", .min = 1e-3, .max = 100.0, .doc = "threshold t_v of the velocity factor", .live = true});
    v.field("t_yaw_rate", t_yaw_rate,
            {.unit = "rad/s", .min = 1e-3, .max = 100.0, .doc = "threshold t_w of the yaw rate factor", .live = true});
    v.field("history_frames", history_frames,
            {.unit = "frames", .min = 2, .max = 64, .doc = "window of the existence factors", .live = true});
    v.section("pedestrian", class_priors[0], "pedestrian size prior");
    v.section("cyclist", class_priors[1], "cyclist size prior");
    v.section("motorcycle", class_priors[2], "motorcycle size prior");
    v.section("car", class_priors[3], "car size prior");
    v.section("truck", class_priors[4], "truck size prior");
    v.field("other_density_scale", other_density_scale,
            {.min = 0.0, .max = 100.0, .doc = "scale of the flat likelihood of the class other", .live = true});
    v.field("hidden_length_speed", hidden_length_speed,
            {.unit = "m/s",
             .min = 0.0,
             .max = 100.0,
             .doc = "a track this fast moving along the line of sight has its length hidden (classified on P(L >= l) and the "
                    "classes' min_speed)",
             .live = true});
    v.field("cut_length_lower_bound", cut_length_lower_bound,
            {.doc = "a length cut by the view is a lower bound for the classifier (P(L >= l))", .live = true});
    v.field("hidden_length_angle_deg", hidden_length_angle_deg,
            {.unit = "deg",
             .min = 0.0,
             .max = 90.0,
             .doc = "half-angle around the line of sight within which the length is hidden (0 = never)",
             .live = true});
    v.field("class_smoothing", class_smoothing, {.min = 0.0, .max = 0.999, .doc = "memory of the smoothed class", .live = true});
    v.field("t_delete_visible", t_delete_visible,
            {.unit = "s", .min = 0.0, .max = 60.0, .doc = "deletion time in visible areas", .live = true});
    v.field("t_delete_occluded", t_delete_occluded,
            {.unit = "s", .min = 0.0, .max = 60.0, .doc = "deletion time in occluded areas", .live = true});
    v.field("delete_out_of_view", delete_out_of_view,
            {.doc = "an unassociated track whose whole box is out of the sensor's view is deleted at once", .live = true});
    v.field("background_hold", background_hold,
            {.doc = "a standing confirmed vehicle track whose box holds learned-background returns (a parked vehicle that became "
                    "background) stays alive where it stands, with no detection or one within its box (background_held)",
             .live = true});
    v.field("background_hold_min_points", background_hold_min_points,
            {.unit = "returns",
             .min = 1,
             .max = 10000,
             .doc = "background returns above the ground its box must hold to be held",
             .live = true});
    v.field("background_hold_margin", background_hold_margin,
            {.unit = "m",
             .min = 0.0,
             .max = 2.0,
             .doc = "the box is grown by this on each side when counting its background returns",
             .live = true});
    v.field("reid_max_gap", reid_max_gap,
            {.unit = "s",
             .min = 0.0,
             .max = 60.0,
             .doc = "a deleted track keeps its identity this long after its last association: a new box at its predicted place "
                    "takes it back (0 = off)",
             .live = true});
    v.field("reid_min_associations", reid_min_associations,
            {.unit = "frames",
             .min = 1,
             .max = 1000,
             .doc = "only tracks associated in at least this many frames are kept for re-identification",
             .live = true});
    v.field("reid_margin", reid_margin,
            {.unit = "m", .min = 0.0, .max = 20.0, .doc = "the lost track's predicted box is grown by this ...", .live = true});
    v.field(
        "reid_margin_rate", reid_margin_rate,
        {.unit = "m/s", .min = 0.0, .max = 20.0, .doc = "... plus this times the time since its last association", .live = true});
    v.field("reid_speed_fraction", reid_speed_fraction,
            {.min = 0.0,
             .max = 2.0,
             .doc = "... and along the heading by this fraction of its speed times that time more (the speed's error)",
             .live = true});
    v.field("reid_size_margin", reid_size_margin,
            {.unit = "m",
             .min = 0.0,
             .max = 20.0,
             .doc = "a box whose sides exceed the lost track's by more than this does not take it back",
             .live = true});
    v.field("t_delete_outside", t_delete_outside,
            {.unit = "s", .min = 0.0, .max = 60.0, .doc = "deletion time outside the map", .live = true});
    v.list("areas", areas, "static map of visible and occluded polygons");
    v.field("birth_away_from_sensor", birth_away_from_sensor,
            {.doc = "a box born outside every lane's reach points away from the sensor (false: the fit's [0, 180) deg)",
             .live = true});
    v.field("lane_reach", lane_reach,
            {.unit = "m",
             .min = 0.0,
             .max = 100.0,
             .doc = "a box outside every lane takes the direction of the nearest lane within this that runs along its axis (0 = "
                    "only inside lanes)",
             .live = true});
    v.list("lanes", lanes, "lanes with their direction of travel: the heading of a box that has not moved yet");
    v.section("learned_lanes", learned_lanes, "directions of travel learned from traffic, used where no lane is configured");
    v.field(
        "duplicate_in_line_gap", duplicate_in_line_gap,
        {.unit = "m",
         .min = 0.0,
         .max = 5.0,
         .doc =
             "two tracks moving alike one right behind the other within this gap are one body: the smaller is deleted (0 = off)",
         .live = true});
    v.field(
        "duplicate_same_motion", duplicate_same_motion,
        {.unit = "m/s", .min = 0.0, .max = 10.0, .doc = "velocity difference below which two in-line tracks move alike", .live = true});
    v.field("birth_overlap_margin", birth_overlap_margin,
            {.unit = "m",
             .min = 0.0,
             .max = 5.0,
             .doc = "an unassociated box overlapping a track box grown by this margin starts no track",
             .live = true});
    v.field("publish_min_associations", publish_min_associations,
            {.unit = "frames",
             .min = 1,
             .max = 100,
             .doc = "tracks associated in fewer frames (birth included) are kept internally but not published",
             .live = true});
    v.field("publish_min_existence", publish_min_existence,
            {.min = 0.0,
             .max = 1.0,
             .doc = "tracks with a lower existence probability are kept internally but not published",
             .live = true});
    v.field("max_tracks", max_tracks, {.min = 1, .max = 4096, .doc = "track capacity", .live = false});
  }
};

}  // namespace rt
