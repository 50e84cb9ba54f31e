// Tracking metrics over plain structs: the recorded tracks against the
// simulator's ground truth, frame by frame, in the base frame's ground plane.
//
// Matching is by box-centre distance in x/y with a 2 m gate (nuScenes style)
// and an optimal (Hungarian) assignment per frame.
//  - CLEAR-MOT (Bernardin & Stiefelhagen 2008, "Evaluating Multiple Object
//    Tracking Performance: The CLEAR MOT Metrics"): correspondences of the
//    previous frame are kept while still within the gate, the rest assigned
//    optimally; an ID switch is a ground-truth object matched to a track other
//    than the one it was last matched to. MOTA = 1 - (FN + FP + IDSW) / GT,
//    MOTP = mean centre distance of the matches [m] (lower is better).
//    Fragmentations: per ground-truth object, matched runs over the frames it is
//    present in, minus one. Mostly tracked: matched in >= 80 % of its frames;
//    mostly lost: < 20 %.
//  - HOTA (Luiten et al. 2021, "HOTA: A Higher Order Metric for Evaluating
//    Multi-Object Tracking"), with similarity S = max(0, 1 - d / 2 m) in place of
//    IoU (as nuScenes-style centre-distance adaptations do), evaluated at
//    alpha = 0.05, 0.10, ..., 0.95 and averaged: DetA = TP / (TP + FN + FP),
//    AssA = sum over TP of A(c), A = TPA / (TPA + FNA + FPA), HOTA = sqrt(DetA AssA),
//    LocA = mean S of the TPs (averaged over the alphas that have TPs). Per frame the assignment maximises
//    S x global alignment score, as in the paper's reference implementation.
//
// Ground-truth objects with fewer than min_hits lidar returns are "ignored"
// (unobservable): a track matched to one in a frame counts neither as a
// true nor a false positive.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/object_list.hpp"

namespace rt::eval {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct TruthObject {
  std::int64_t id = 0;
  ObjectClass cls = ObjectClass::kOther;
  double x = 0, y = 0, z = 0, l = 0, w = 0, h = 0, yaw = 0, vx = 0, vy = 0;  // base frame [m, rad, m/s]
  int hits = 0;
};
struct TruthFrame {
  std::int64_t frame = 0;
  double stamp = 0;  // [s] sensor time of the frame
  std::vector<TruthObject> objects;
};

struct TrackObject {
  std::int64_t id = 0;
  ObjectClass cls = ObjectClass::kOther;
  std::array<double, kNumClasses> class_probs{};
  double existence = 0;
  int confirmed = -1;  // the recording's flag: 1 confirmed, 0 tentative, -1 not recorded (existence decides)
  double x = 0, y = 0, z = 0, l = 0, w = 0, h = 0, yaw = 0, vx = 0, vy = 0, yaw_rate = 0;
};
struct TrackFrame {
  std::int64_t frame = 0;
  double stamp = 0;          // [s]
  double latency_ms = kNaN;  // NaN when the recording has none
  std::vector<TrackObject> objects;
};

struct EvalOptions {
  double gate_m = 2.0;               // [m] centre-distance gate
  int min_hits = 1;                  // ground truth with fewer returns is ignored
  int visible_hits = 20;             // "missed object": visible with >= this many returns ...
  double visible_s = 1.0;            // ... for at least this long [s] (summed over frames) ...
  double mostly_tracked = 0.8;       // MT threshold (fraction of frames matched)
  double mostly_lost = 0.2;          // ML threshold
  double true_track_ratio = 0.5;     // a track matched in >= this fraction of its frames is "true"
  double confirmed_existence = 0.5;  // a track without a recorded flag is confirmed at this existence
  // Box overlap of vehicles (BoxOverlapStats): the band of horizontal
  // distance from the sensor's foot (the base frame's origin) and the IoU a
  // box must reach.
  double overlap_min_range_m = 20.0;
  double overlap_max_range_m = 40.0;
  double overlap_iou = 0.5;
};

// A track is confirmed by its recorded flag, or else by its existence.
inline bool confirmed(const TrackObject& o, const EvalOptions& opt) noexcept {
  return o.confirmed >= 0 ? o.confirmed == 1 : o.existence >= opt.confirmed_existence;
}

// One evaluated frame: the ground truth and the tracks at the same time.
struct EvalFrame {
  double stamp = 0;
  std::vector<TruthObject> gt;
  std::vector<TrackObject> trk;
  double latency_ms = kNaN;
  bool has_tracks = true;  // false: the recording has no frame for this stamp
};

// Pairs frames by stamp (nearest within half a frame period), keeps the truth
// frames inside the recording's time span, and drops the ignored ground truth.
// `period_s` <= 0: taken from the truth stamps (median step).
std::vector<EvalFrame> align_frames(const std::vector<TruthFrame>& truth, const std::vector<TrackFrame>& tracks,
                                    const EvalOptions& opt, double period_s = 0.0);

// Minimum-cost assignment (Hungarian / Kuhn-Munkres with potentials) of a
// rows x cols cost matrix (row-major). Returns for each row its column or -1.
// Costs >= `forbidden` never appear in the result (they stay unassigned).
std::vector<int> assign_min_cost(const std::vector<double>& cost, int rows, int cols, double forbidden);

struct Match {
  int gt = 0;       // index into EvalFrame::gt
  int trk = 0;      // index into EvalFrame::trk
  double dist = 0;  // [m]
};
using FrameMatches = std::vector<std::vector<Match>>;  // per frame

struct ClearMot {
  double mota = kNaN, motp = kNaN;  // MOTP [m]
  std::int64_t gt = 0, tp = 0, fp = 0, fn = 0, idsw = 0, frag = 0;
  int gt_ids = 0, mostly_tracked = 0, partially_tracked = 0, mostly_lost = 0;
  int track_ids = 0;
};
// CLEAR-MOT and its correspondences (used by the error, class and existence figures).
ClearMot clear_mot(const std::vector<EvalFrame>& frames, const EvalOptions& opt, FrameMatches* matches = nullptr);

struct Hota {
  double hota = kNaN, deta = kNaN, assa = kNaN, loca = kNaN;  // averaged over alpha
  std::vector<double> alpha, hota_a, deta_a, assa_a, loca_a;  // per alpha
};
Hota hota(const std::vector<EvalFrame>& frames, const EvalOptions& opt);

struct Deviations {
  // Per match (track - truth): forward / lateral in the truth's heading frame [m],
  // orientation [deg] (pedestrians excluded: no heading from a cylinder), dims [m].
  std::vector<double> forward, lateral, orientation_deg, dl, dw, dh, speed;
  double pose_rmse = kNaN;       // [m] centre distance
  double dimension_rmse = kNaN;  // [m] over l, w, h together
  double length_rmse = kNaN, width_rmse = kNaN, height_rmse = kNaN;
  double orientation_rmse_deg = kNaN;
  // Orientation by kind: vehicles (car, truck, motorcycle), moving or not;
  // pedestrians and cyclists while they move faster than 0.5 m/s (truth).
  std::vector<double> orientation_vehicle_deg, orientation_vru_deg;
  double orientation_vehicle_rmse_deg = kNaN, orientation_vru_rmse_deg = kNaN;
  // Vehicles split: those that move at some time in the scene (their heading
  // is observable from their motion), and those that never move, whose front
  // a box does not show (the simulator's actors are boxes): their axis error
  // (modulo 180 deg) and the share of their frames facing the wrong way.
  std::vector<double> orientation_vehicle_moved_deg, orientation_vehicle_unmoved_axis_deg;
  double orientation_vehicle_moved_rmse_deg = kNaN, orientation_vehicle_unmoved_axis_rmse_deg = kNaN;
  double vehicle_unmoved_reversed_share = kNaN;
  double velocity_rmse = kNaN;  // [m/s] |v_track - v_truth|
};
Deviations deviations(const std::vector<EvalFrame>& frames, const FrameMatches& m);

struct ClassStats {
  int tracks = 0, correct = 0;  // per-track majority class vs the class of the majority truth
  double accuracy = kNaN;
  double frame_accuracy = kNaN;                                       // per matched pair
  std::array<std::array<int, kNumClasses>, kNumClasses> confusion{};  // [true][predicted], per track
};
ClassStats classes(const std::vector<EvalFrame>& frames, const FrameMatches& m);

struct ExistenceStats {
  int true_tracks = 0, false_tracks = 0;
  int false_confirmed = 0;                     // false tracks confirmed (EvalOptions::confirmed_existence) in some frame
  double mean_true = kNaN, mean_false = kNaN;  // mean over tracks of their mean existence
  std::vector<double> per_track_true, per_track_false;
};
ExistenceStats existence(const std::vector<EvalFrame>& frames, const FrameMatches& m, const EvalOptions& opt);

// How soon objects are confirmed: per ground-truth object first seen with
// at least visible_hits returns, the frames from that frame to the first in
// which it is matched to a confirmed track, both counted (1: confirmed in
// its first such frame). Objects never matched to a confirmed track count
// in `objects`, not in `frames`.
struct ConfirmationStats {
  int objects = 0, confirmed = 0;
  std::vector<double> frames;
  double median = kNaN, p90 = kNaN;
};
ConfirmationStats confirmation(const std::vector<EvalFrame>& frames, const FrameMatches& m, const EvalOptions& opt);

// How well vehicles' boxes fit them: per vehicle (car or truck), from the
// first frame in which it is matched to a confirmed track on, its frames at
// overlap_min_range_m .. overlap_max_range_m from the sensor's foot. A frame
// is good when the vehicle's matched box has a bird's-eye-view IoU of at
// least overlap_iou with its own; a frame without a match counts as not good.
struct BoxOverlapStats {
  double min_range_m = 0, max_range_m = 0, min_iou = 0;  // the options it was computed with
  int vehicles = 0;                                      // vehicles with such frames
  int frames = 0, good = 0;                              // their frames in the band, and the good ones
  double share = kNaN;                                   // good / frames
  double iou_median = kNaN;                              // over the matched frames in the band
  std::vector<double> iou;                               // per matched frame in the band
};
BoxOverlapStats box_overlap(const std::vector<EvalFrame>& frames, const FrameMatches& m, const EvalOptions& opt);

// The frames with the tentative tracks removed (what a consumer that keeps
// only confirmed objects sees).
std::vector<EvalFrame> confirmed_only(std::vector<EvalFrame> frames, const EvalOptions& opt);

struct LatencyStats {
  int frames = 0;
  double mean = kNaN, p50 = kNaN, p90 = kNaN, p95 = kNaN, p99 = kNaN, max = kNaN;  // [ms]
  double under_50 = kNaN, under_100 = kNaN;                                        // fractions
  std::vector<double> values;
};
LatencyStats latency(const std::vector<TrackFrame>& tracks);

// Percentile by linear interpolation between closest ranks (q in [0, 1]).
double percentile(std::vector<double> v, double q);

struct IdStats {
  int missed_objects = 0;  // visible long enough, never matched
  int broken = 0;          // truth objects matched by more than one track id
  std::vector<std::int64_t> missed_ids;
};
IdStats id_stats(const std::vector<EvalFrame>& frames, const FrameMatches& m, const EvalOptions& opt, double period_s);

struct EvalResult {
  int frames = 0, frames_without_tracks = 0;
  double period_s = 0;
  ClearMot clear;
  ClearMot clear_confirmed;  // over the confirmed tracks only
  ConfirmationStats confirm;
  Hota hota;
  Deviations dev;
  ClassStats cls;
  ExistenceStats ex;
  LatencyStats lat;
  IdStats ids;
  BoxOverlapStats overlap;
};
EvalResult evaluate(const std::vector<TruthFrame>& truth, const std::vector<TrackFrame>& tracks, const EvalOptions& opt);

// JSON lines readers (throw std::runtime_error naming the file and line).
std::vector<TruthFrame> read_truth_jsonl(const std::string& path);
std::vector<TrackFrame> read_tracks_jsonl(const std::string& path);
ObjectClass class_from_name(const std::string& s) noexcept;

// The figures as JSON text and as a printed table.
std::string result_json(const EvalResult& r);
std::string result_table(const EvalResult& r);

}  // namespace rt::eval
