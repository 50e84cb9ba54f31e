#include "track/tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/portable_math.hpp"
#include "core/relative_motion.hpp"
#include "detect/box_fitting.hpp"
#include "track/static_map.hpp"

namespace rt {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kHalfPi = 0.5 * kPi;
constexpr double kGatedCost = 1e6;  // cost of a pair beyond c_max (kept finite for the solver)

// The k in {0, 1, 2, 3} for which angle + k·90° is closest to `ref`.
int quadrant_to(double angle, double ref) noexcept {
  int best = 0;
  double best_err = 1e9;
  for (int k = 0; k < 4; ++k) {
    const double e = std::abs(wrap_angle(angle + k * kHalfPi - ref));
    if (e < best_err) {
      best_err = e;
      best = k;
    }
  }
  return best;
}

// A side of box `b` is measured from one of its ends: the centre moves by
// +half or -half along (ux, uy). Of the two, the shift that puts the centre
// nearest the predicted centre (px, py) -- the end the prediction agrees
// with -- and how far from the prediction it leaves the centre.
struct EndShift {
  bool plus = false;  // +half chosen
  double shift = 0.0;
  double error = 0.0;
};
EndShift shift_toward_prediction(double px, double py, const Box2& b, double ux, double uy, double half) noexcept {
  const double along = (px - b.x) * ux + (py - b.y) * uy;  // predicted centre, from the box's
  const bool plus = std::abs(along - half) < std::abs(along + half);
  const double shift = plus ? half : -half;
  return {plus, shift, std::abs(along - shift)};
}
}  // namespace

Tracker::Tracker(const DetectionConfig& detection, const TrackingConfig& tracking, std::size_t max_points, const ViewLimits& view)
    : detection_(detection),
      tracking_(tracking),
      view_(view),
      detector_(detection, max_points, static_cast<std::size_t>(std::max(1, tracking.max_tracks)) * 4, view) {
  const auto max_tracks = static_cast<std::size_t>(std::max(1, tracking_.max_tracks));
  const std::size_t max_det = max_tracks * 4;
  tracks_.reserve(max_tracks);
  lost_.reserve(max_tracks);
  hints_.reserve(max_tracks);
  detections_.reserve(max_det);
  learned_lanes_.configure(tracking.learned_lanes, MountingConfig{});
  det_track_.reserve(max_det);
  track_det_.reserve(max_tracks);
  duplicate_.reserve(max_tracks);
  rows_.reserve(max_tracks);
  cols_.reserve(max_det);
  cost_.reserve(max_tracks * max_det);
  row_to_col_.reserve(max_det);
  hungarian_.reserve(max_tracks, max_det);
}

void Tracker::reconfigure(const DetectionConfig& detection, const TrackingConfig& tracking) {
  detection_ = detection;
  tracking_ = tracking;
  tracking_.max_tracks = static_cast<int>(tracks_.capacity());  // capacity is fixed at construction
  detector_.reconfigure(detection);
  learned_lanes_.configure(tracking.learned_lanes, learned_lanes_mounting_);
}

void Tracker::set_mounting(const MountingConfig& mounting) {
  learned_lanes_mounting_ = mounting;
  learned_lanes_.configure(tracking_.learned_lanes, mounting);
}

void Tracker::set_view(const ViewLimits& view) noexcept {
  view_ = view;
  detector_.set_view(view);
}

Tracker::EndCut Tracker::end_cut(const Box2& b, double height, int axis, int sign, bool sparse_counts) const noexcept {
  // Samples just beyond the end (0.5 m out), across it and at two heights:
  // any of them out of view, and the object may go on there unseen.
  if (!view_.known) return EndCut::kNone;
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double ux = axis == 0 ? c : -s, uy = axis == 0 ? s : c;  // the axis
  const double half = 0.5 * (axis == 0 ? b.l : b.w), across = 0.5 * (axis == 0 ? b.w : b.l);
  const double ex = b.x + sign * (half + 0.5) * ux, ey = b.y + sign * (half + 0.5) * uy;
  const double top = std::max(0.5, height);
  // The far end of a sparsely sampled top: the next beam lands metres beyond it.
  const double ox = b.x - sign * half * ux, oy = b.y - sign * half * uy;  // the other end
  const double r_end = rt::norm2d(ex, ey);
  for (const double a : {-across, 0.0, across}) {
    const double px = ex - a * uy, py = ey + a * ux;
    for (const double z : {0.3, top}) {
      if (!view_.visible(px, py, z)) return EndCut::kView;
    }
  }
  if (sparse_counts && tracking_.end_sampling_gap > 0.0 && r_end > rt::norm2d(ox, oy) &&
      view_.beam_gap(r_end, height) > tracking_.end_sampling_gap) {
    return EndCut::kSampling;
  }
  return EndCut::kNone;
}

bool Tracker::out_of_view(const Track& t) const noexcept {
  // Every corner of the box and its centre, at the bottom and the top,
  // outside the sensor's view (range, field of view, the blind zone under
  // the pole): nothing of it can be seen, and nothing will update it there.
  if (!view_.known) return false;
  const Box2 box = box_of(t);  // the box published
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const double hl = 0.5 * box.l, hw = 0.5 * box.w;
  const double top = std::max(0.5, t.dims[2].mean());
  for (const double a : {-1.0, 0.0, 1.0}) {
    for (const double b : {-1.0, 0.0, 1.0}) {
      const double x = t.x(0) + a * hl * c - b * hw * s, y = t.x(1) + a * hl * s + b * hw * c;
      for (const double z : {0.3, top}) {
        if (view_.visible(x, y, z)) return false;
      }
    }
  }
  return true;
}

void Tracker::reset() noexcept {
  tracks_.clear();
  lost_.clear();
  have_stamp_ = false;
}

DimensionModel Tracker::dim_model(int i) const noexcept {
  DimensionModel m;
  m.cell = tracking_.dim_cell;
  m.d_max = tracking_.dim_max[static_cast<std::size_t>(i)];
  m.alpha = tracking_.dim_alpha;
  m.p_max = tracking_.dim_p_max;
  m.p_min = tracking_.dim_p_min;
  return m;
}

void Tracker::predict(Track& t, double dt, double now) const noexcept {
  // Input u from the history over t_history (paper, "State fusion"): the
  // least-squares slope of the estimated velocity and yaw rate over the
  // window; u = 0 (constant velocity) with too little history. The slope is
  // only trusted once the velocity has converged (σ_v below
  // input_min_vel_std): during the first frames the estimate's own transient
  // (0 -> true speed) would read as acceleration and, fed back through B,
  // make the velocity oscillate.
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  const TrackHistory& h = t.history;
  const double vel_std = std::sqrt(0.5 * (t.P(2, 2) + t.P(3, 3)));
  const bool coasting = tracking_.coast_constant_velocity && !t.associated;
  if (!coasting && tracking_.t_history > 0.0 && h.size() >= 4 && vel_std < tracking_.input_min_vel_std) {
    double st = 0, sx = 0, sy = 0, sw = 0, stt = 0, stx = 0, sty = 0, stw = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < h.size(); ++i) {
      const HistorySample& s = h.at(i);
      if (now - s.t > tracking_.t_history + 1e-6) break;
      const double tt = s.t - now;
      st += tt;
      stt += tt * tt;
      sx += s.vx;
      sy += s.vy;
      sw += s.yaw_rate;
      stx += tt * s.vx;
      sty += tt * s.vy;
      stw += tt * s.yaw_rate;
      ++n;
    }
    const double nn = static_cast<double>(n);
    const double den = nn * stt - st * st;
    const double span = n > 0 ? h.at(0).t - h.at(n - 1).t : 0.0;
    if (n >= 4 && span >= 0.5 * tracking_.t_history && den > 1e-12) {
      const double amax = tracking_.max_input_acc, wmax = tracking_.max_input_yaw_acc;
      // A dead band keeps the loop (u -> prediction -> velocity -> u) from
      // ringing on the small slopes of a constant-velocity track.
      auto band = [](double a, double dead, double lim) {
        const double m = std::max(0.0, std::abs(a) - dead);
        return std::clamp(a < 0.0 ? -m : m, -lim, lim);
      };
      u(0) = band((nn * stx - st * sx) / den, tracking_.input_deadband_acc, amax);
      u(1) = band((nn * sty - st * sy) / den, tracking_.input_deadband_acc, amax);
      u(2) = band((nn * stw - st * sw) / den, tracking_.input_deadband_yaw_acc, wmax);
    }
  }
  const MotionNoise w{tracking_.q_ax, tracking_.q_ay, tracking_.q_yaw_acc};
  kf_predict(t.x, t.P, dt, u, w);
}

double Tracker::class_length(const Track& t, const Detection& d, const Box2& b, double at_least) const noexcept {
  // The classes: the detection's, its length a lower bound, times the track's smoothed vector.
  const double sd = tracking_.dim_meas_std;
  ClassVector p = classify(tracking_, b.l, sd, b.w, sd, -1.0, d.height, sd, true, false);
  for (std::size_t j = 0; j < p.size(); ++j) p[j] *= t.cls_smoothed[j];
  return expected_extent(tracking_, p, 0, at_least);
}

Tracker::Measurement Tracker::measure(const Track& t, const Detection& d) const noexcept {
  Box2 b = d.box;
  // Rolling shutter: the points were taken t_offset after the stamp.
  b.x -= t.x(2) * d.t_offset_s;
  b.y -= t.x(3) * d.t_offset_s;
  const double speed = rt::norm2d(t.x(2), t.x(3));
  // A standing object shows the same every frame: a far top sampled sparsely
  // is what it is, and a side seen end-on will not show more (see below).
  // Young tracks (v = 0 at birth) count as moving until the velocity is known.
  const bool moving = !standing(t);
  bool with_yaw = true;
  double r_yaw = tracking_.r_yaw_deg * kDeg;
  double yaw_meas = 0.0;                  // set by either branch below
  std::array<bool, 2> cut{false, false};  // l and w axis: an end cut by the edge of the view
  bool length_view_cut = false;           // an end of the length beyond the edge of the view (not a sampling gap)
  double prior_length = 0.0;              // [m] the length completed from the class prior (0: not)
  double prior_dir = 0.0;                 // its hidden end: +1 or -1 along the heading
  double shift_x = 0.0, shift_y = 0.0;    // [m] the state's move to the completed box before the update
  bool merged = false;                    // the length has a neighbour merged in (seen_l keeps it out)
  double grow_x = 0.0, grow_y = 0.0;      // [m] growth of a cut box into its cut side
  if (d.cylinder) {
    // A cylinder carries no heading; a moving one takes it from the velocity.
    with_yaw =
        speed > tracking_.cylinder_heading_speed && t.assoc_frames >= static_cast<std::uint32_t>(tracking_.heading_align_frames);
    yaw_meas = std::atan2(t.x(3), t.x(2));
    r_yaw = tracking_.r_yaw_velocity_deg * kDeg;
  } else {
    // The box is symmetric under 90° turns (l and w swap) and 180° turns:
    // take the one closest to the track's heading, so a fit never flips it.
    const int k = quadrant_to(b.yaw, t.x(4));
    yaw_meas = wrap_angle(b.yaw + k * kHalfPi);
    if (k % 2 == 1) std::swap(b.l, b.w);
    b.yaw = yaw_meas;
    // A box whose one end is cut by the edge of the view (the range limit, the
    // field of view, a top sampled too sparsely to show where it ends) is
    // measured by its other end, the object's real one: the centre fed to
    // the filter is that end plus half the side known so far (the settled
    // estimate or the longest side seen), so the filter sees the real end
    // move, not the edge of the view. Where the box has grown beyond the
    // known side, the state is moved into the cut side by half the growth
    // after the update: the box grows there instead of the centre lagging.
    const double settled = tracking_.dim_settled_std;
    // A length above its settled estimate by more than a limit has a
    // neighbour merged in: moving, dim_lower_bound_jump (two cars one behind
    // the other, one cluster); standing, standing_growth_margin (a standing
    // object does not grow: a cyclist crossing 0.4 m in front of a car
    // waiting to turn). The end that agrees with the prediction is the
    // object's; the box is taken as that end and the settled length
    // (tracking.merged_box_by_prediction).
    const double merge_limit = moving ? tracking_.dim_lower_bound_jump : tracking_.standing_growth_margin;
    if (tracking_.merged_box_by_prediction && merge_limit > 0.0 && t.dims[0].stddev() < settled &&
        b.l > t.dims[0].mean() + merge_limit) {
      const double c = std::cos(b.yaw), s = std::sin(b.yaw);
      const double g = shift_toward_prediction(t.x(0), t.x(1), b, c, s, 0.5 * (b.l - t.dims[0].mean())).shift;
      b.x += g * c;
      b.y += g * s;
      b.l = t.dims[0].mean();
      merged = true;
    }
    bool held = false;
    double length_fed = b.l;  // [m] the length the centre fed to the filter stands for
    for (int axis = 0; axis < 2; ++axis) {
      const EndCut end_pos = end_cut(b, d.height, axis, +1, moving), end_neg = end_cut(b, d.height, axis, -1, moving);
      bool cut_pos = end_pos != EndCut::kNone, cut_neg = end_neg != EndCut::kNone;
      // An end beyond the edge of the view hides what lies there; a sparsely
      // sampled one ends within a beam gap of where it is seen.
      if (axis == 0) length_view_cut = end_pos == EndCut::kView || end_neg == EndCut::kView;
      cut[static_cast<std::size_t>(axis)] = cut_pos || cut_neg;
      if (!cut_pos && !cut_neg) continue;
      const auto& grid = t.dims[static_cast<std::size_t>(axis)];
      const double seen = axis == 0 ? t.seen_l : t.seen_w;
      const double side = axis == 0 ? b.l : b.w;
      // The longest side seen or the settled estimate; standing, the settled
      // estimate alone (the maximum of what a neighbour merged in for a frame
      // would hold for good). A width seen is held to the settled estimate
      // plus tracking.cut_width_seen_margin: the widest box seen may be a
      // diagonal fit of a car entering at the edge of the view (3.4 m for a
      // 1.9 m car, which later moved its centre 0.8 m sideways whenever a
      // side was cut).
      const double est = grid.stddev() < settled ? grid.mean() : 0.0;
      const double seen_held = axis == 1 && est > 0.0 ? std::min(seen, est + tracking_.cut_width_seen_margin) : seen;
      const double unaided = moving || est <= 0.0 ? std::max(seen_held, est) : est;
      // A length beyond the edge of the view and never seen whole: the class
      // prior's expected length given at least what is seen.
      const double prior = axis == 0 && tracking_.cut_length_from_class && length_view_cut && !t.length_whole_seen
                               ? class_length(t, d, b, std::max(side, unaided))
                               : 0.0;
      double known = std::max(unaided, prior);
      if (known <= 0.0) continue;
      const double c = std::cos(b.yaw), s = std::sin(b.yaw);
      const double ux = axis == 0 ? c : -s, uy = axis == 0 ? s : c;
      if (cut_pos && cut_neg) {
        // Both ends may go on unseen (a truck passing under the pole: its top
        // beyond the real rear is in the blind zone too). The end that lies
        // where the prediction puts it (within tracking.end_agreement) is the
        // real one; with neither, the box is measured as it is.
        const EndShift e = shift_toward_prediction(t.x(0), t.x(1), b, ux, uy, 0.5 * (known - side));
        if (e.error > tracking_.end_agreement) continue;
        (e.plus ? cut_neg : cut_pos) = false;  // +half (dir +1 below): the + end is the cut one
      }
      const double dir = cut_pos ? 1.0 : -1.0;
      if (prior > unaided) {
        if (t.prior_dir == -dir) {
          known = unaided;  // the hidden end changed sides: the completion is not trusted this frame
        } else {
          // The completed length differs from the box the state stands for:
          // the box changes at its hidden end and the seen end stays, so the
          // filter sees the seen end move, not the prior's change.
          const double before = box_of(t).l;
          shift_x += 0.5 * (known - before) * dir * ux;
          shift_y += 0.5 * (known - before) * dir * uy;
          prior_length = known;
          prior_dir = dir;
        }
      }
      const double g = 0.5 * (known - side) * dir;  // observed end + known/2
      b.x += g * ux;
      b.y += g * uy;
      if (axis == 0) length_fed = known;
      if (side > known) {
        grow_x += 0.5 * (side - known) * dir * ux;
        grow_y += 0.5 * (side - known) * dir * uy;
      }
      held = true;
    }
    // A partly visible box is short on its far side: once the size is
    // settled, keep the edge nearest the sensor and grow the box away from
    // it (moving fast: the end that agrees with the prediction, below).
    if (!held && t.assoc_frames >= 3) {
      const double c = std::cos(b.yaw), s = std::sin(b.yaw);
      // Only a settled estimate is trusted to grow the box (a young grid is
      // still biased towards d_max by its uninformed prior).
      const double l_est = t.dims[0].stddev() < settled ? t.dims[0].mean() : 0.0;
      const double w_est = t.dims[1].stddev() < settled ? t.dims[1].mean() : 0.0;
      const double along = b.x * c + b.y * s;  // the sensor is at the origin
      const double across = -b.x * s + b.y * c;
      if (l_est > b.l) {
        double g = 0.5 * (l_est - b.l) * (along >= 0.0 ? 1.0 : -1.0);
        // Fast enough, the end that agrees with the prediction stays
        // (tracking.end_by_prediction_speed: an object passing in front
        // hides the near end).
        if (moving && tracking_.end_by_prediction_speed > 0.0 && speed > tracking_.end_by_prediction_speed) {
          g = shift_toward_prediction(t.x(0), t.x(1), b, c, s, g).shift;
        }
        b.x += g * c;
        b.y += g * s;
        length_fed = l_est;
      }
      if (w_est > b.w) {
        const double g = 0.5 * (w_est - b.w) * (across >= 0.0 ? 1.0 : -1.0);
        b.x -= g * s;
        b.y += g * c;
      }
    }
    // The completion from the class prior has ended (the length is seen
    // whole, or the view no longer cuts it): the box changes at the end that
    // was hidden, the seen end stays, as while it was completed.
    if (t.prior_length > 0.0 && prior_length <= 0.0) {
      const double d_len = 0.5 * (length_fed - t.prior_length) * t.prior_dir;
      shift_x += d_len * std::cos(b.yaw);
      shift_y += d_len * std::sin(b.yaw);
    }
  }
  Measurement m;
  m.box = b;
  m.yaw = yaw_meas;
  m.with_yaw = with_yaw;
  m.r_yaw = r_yaw;
  m.cut = cut;
  m.length_view_cut = length_view_cut;
  m.prior_length = prior_length;
  m.prior_dir = prior_dir;
  m.shift_x = shift_x;
  m.shift_y = shift_y;
  m.merged = merged;
  m.moving = moving;
  m.grow_x = grow_x;
  m.grow_y = grow_y;
  return m;
}

void Tracker::update(Track& t, const Detection& d, const Measurement& m, TrackerStats& stats) noexcept {
  const Box2& b = m.box;
  const bool moving = m.moving, merged = m.merged;
  const std::array<bool, 2>& cut = m.cut;
  t.length_cut = cut[0];
  t.x(0) += m.shift_x;
  t.x(1) += m.shift_y;
  kf_update(t.x, t.P, Eigen::Vector3d(b.x, b.y, m.yaw), m.with_yaw, tracking_.r_pos, m.r_yaw);
  t.x(0) += m.grow_x;
  t.x(1) += m.grow_y;
  // Dimensions (measured sides, not the grown box).
  double l = d.box.l, w = d.box.w;
  if (!d.cylinder && quadrant_to(d.box.yaw, t.x(4)) % 2 == 1) std::swap(l, w);
  // Standing, a length with a neighbour merged in is not measured: the grid
  // taking it would grow the box toward the neighbour until the rule above
  // no longer holds it (moving, the grid takes it as below: a moving object
  // may show more of itself).
  const bool l_merged_standing = merged && !moving;
  t.meas_aspect = w > 1e-3 ? l / w : 0.0;
  t.meas_l = l;
  t.meas_w = w;
  if (!merged) t.seen_l = std::max(t.seen_l, l);
  t.seen_w = std::max(t.seen_w, w);
  t.meas_volume = l * w * d.height;
  // A side that points at the sensor is seen end-on: its far end hides
  // behind its near end, so a short measurement of it is no evidence of a
  // short object (the cyclist riding toward the sensor). Such a side may
  // grow but does not shrink (the project's addition to the paper's grid).
  const double los = std::atan2(b.y, b.x);
  const double radial = std::cos(tracking_.end_on_angle_deg * kDeg);
  // A side cut by the view is a lower bound too. For a standing object only
  // a cut by the edge of the view counts (the last car of a queue reaching
  // out of range), not end-on sides or a sparsely sampled top: what it shows
  // does not change, so its measurement is as good as it gets, and a side
  // that only grows would keep for good what a neighbour merged into it for
  // a few frames (a parked truck held 1.3 m too wide for the whole scene).
  const bool l_end_on = (moving && std::abs(std::cos(t.x(4) - los)) > radial) || cut[0];
  const bool w_end_on = (moving && std::abs(std::sin(t.x(4) - los)) > radial) || cut[1];
  const double sd = tracking_.dim_meas_std;
  const double settled = tracking_.dim_settled_std;  // an unsettled grid always takes the measurement
  // A lower-bound length longer than the estimate lifts the grid at once
  // (tracking.dim_lower_bound_growth); a settled one not by more than
  // dim_lower_bound_jump.
  const double l_est = t.dims[0].mean();
  const bool l_grows = tracking_.dim_lower_bound_growth && !d.cylinder && l_end_on && l > l_est &&
                       (t.dims[0].stddev() >= settled || l - l_est <= tracking_.dim_lower_bound_jump);
  if (l_grows) {
    t.dims[0].update_lower_bound(l, sd, dim_model(0));
  } else if (!l_merged_standing && !(l_end_on && l < l_est && t.dims[0].stddev() < settled)) {
    t.dims[0].update(l, sd, dim_model(0));
  }
  if (!(w_end_on && w < t.dims[1].mean() && t.dims[1].stddev() < settled)) t.dims[1].update(w, sd, dim_model(1));
  // A length measured with neither end beyond the edge of the view has been
  // seen whole: from then on the grid, not the class prior, completes it.
  if (!m.length_view_cut && !merged) t.length_whole_seen = true;
  t.prior_length = m.prior_length;
  t.prior_dir = m.prior_dir;
  if (m.prior_length > 0.0) ++stats.cases[static_cast<std::size_t>(MeasurementCase::kClassLength)];
  t.dims[2].update(d.height, sd, dim_model(2));
  t.z = 0.5 * t.dims[2].mean();
  t.num_points = d.num_points;
  t.cylinder = d.cylinder;
  t.associated = true;
  ++t.assoc_frames;
  t.evidence = std::min(t.evidence + evidence_of(l, w, d.height, d.num_points), tracking_.evidence_max);
  align_heading(t, d.cylinder, stats);
}

double Tracker::evidence_of(double l, double w, double h, std::uint32_t num_points) const noexcept {
  const double sd = tracking_.dim_meas_std;
  const ClassVector c = classify(tracking_, l, sd, w, sd, -1.0, h, sd);
  return detection_evidence(tracking_, num_points, 1.0 - c[static_cast<std::size_t>(ObjectClass::kOther)]);
}

void Tracker::confirm(Track& t) const noexcept {
  if (t.existence >= tracking_.confirm_existence && t.assoc_frames >= static_cast<std::uint32_t>(tracking_.publish_min_associations))
    t.confirmed = true;
}

void Tracker::align_heading(Track& t, bool cylinder, TrackerStats& stats) const noexcept {
  // The heading is born modulo 180° (and a box seen from one side can be
  // born 90° off). Once the velocity is trusted, the heading is snapped to
  // the velocity's quadrant: it never points against the motion. A cylinder
  // (a pedestrian) has no heading of its own: it follows the velocity from
  // cylinder_heading_speed on (a walker at 1.2 m/s would otherwise turn
  // round only as fast as the yaw-rate noise lets it).
  const double speed = rt::norm2d(t.x(2), t.x(3));
  if (t.assoc_frames < static_cast<std::uint32_t>(tracking_.heading_align_frames)) return;
  if (speed < (cylinder ? tracking_.cylinder_heading_speed : tracking_.heading_align_speed)) {
    if (!cylinder) align_static_box(t, stats);
    if (!t.heading_from_motion) orient_unmoved(t, cylinder, stats);
    return;
  }
  const int k = quadrant_to(t.x(4), std::atan2(t.x(3), t.x(2)));
  // A car's or a truck's heading, once the motion has set it, turns round
  // only when the motion stays reversed for heading_align_frames: these do
  // not turn on the spot, and a filter that rings after a stop swings its
  // velocity backwards for a few frames (walkers and riders follow at once).
  const ObjectClass cls = argmax_class(t.cls_smoothed);
  const bool vehicle = cls == ObjectClass::kCar || cls == ObjectClass::kTruck;
  if (k == 2 && vehicle && t.heading_from_motion && ++t.reversed_frames < static_cast<std::uint32_t>(tracking_.heading_align_frames))
    return;
  t.reversed_frames = 0;
  t.heading_from_motion = true;
  if (k == 0) return;
  // A 90° snap swaps l and w: only where the box could not tell them apart
  // (a young track, or a near-square box). An established elongated track
  // that lags its velocity is turning, not mislabelled: only 180° applies.
  if (k % 2 == 1) {
    const double ratio = t.dims[0].mean() / std::max(1e-3, t.dims[1].mean());
    // Young, unless its length is settled beyond what any vehicle is wide
    // (heading_known_length): the velocity of a box whose neighbour merges
    // into it for a few frames swings, and a parked 7 m truck is not 90° off.
    // A settled short side (the 2.5 m front face of a truck coming head-on)
    // may still be the width.
    const bool known = t.dims[0].stddev() < tracking_.dim_settled_std && t.dims[0].mean() > tracking_.heading_known_length &&
                       ratio >= tracking_.heading_square_ratio;
    const bool young =
        !known && t.assoc_frames < static_cast<std::uint32_t>(tracking_.heading_align_frames + tracking_.heading_young_frames);
    const bool square = ratio > 1.0 / tracking_.heading_square_ratio && ratio < tracking_.heading_square_ratio;
    if (!young && !square && !cylinder) return;
  }
  t.x(4) = wrap_angle(t.x(4) + k * kHalfPi);
  if (k % 2 == 1) {
    t.dims[0].swap(t.dims[1]);
    std::swap(t.meas_l, t.meas_w);
    std::swap(t.seen_l, t.seen_w);
  }
  ++stats.heading_corrections;
}

void Tracker::align_static_box(Track& t, TrackerStats& stats) const noexcept {
  // Without motion only the box tells the heading: l is the longer side.
  // A settled width clearly above the settled length is a box held 90° off
  // (born from its short end face): turn it and swap the sides.
  const double settled = tracking_.dim_settled_std;
  if (t.dims[0].stddev() >= settled || t.dims[1].stddev() >= settled) return;
  if (t.dims[1].mean() < tracking_.heading_square_ratio * t.dims[0].mean()) return;
  t.x(4) = wrap_angle(t.x(4) + kHalfPi);
  t.dims[0].swap(t.dims[1]);
  std::swap(t.meas_l, t.meas_w);
  std::swap(t.seen_l, t.seen_w);
  ++stats.heading_corrections;
}

void Tracker::orient_unmoved(Track& t, bool cylinder, TrackerStats& stats) const noexcept {
  // A box tells its axis, not its direction: until the motion shows it, the
  // heading in a lane is the lane's (modulo the box's 180°); outside every
  // lane, that of the nearest lane along its axis (travel_direction_along); with none,
  // nothing tells it and the box keeps what it has. Turned only when
  // more than 120° off, so a box near 90° to the lane does not swing back
  // and forth. A cylinder has no heading of its own: in a lane it takes the
  // lane's, elsewhere it keeps the paper's 0°.
  double ref = 0.0;
  const bool known = travel_direction(t.x(0), t.x(1), ref) || (!cylinder && travel_direction_along(t.x(0), t.x(1), t.x(4), ref));
  if (!known) return;
  if (cylinder) {
    t.x(4) = wrap_angle(ref);
    return;
  }
  if (std::cos(t.x(4) - ref) >= -0.5) return;
  t.x(4) = wrap_angle(t.x(4) + kPi);
  ++stats.heading_corrections;
}

bool Tracker::travel_direction(double x, double y, double& heading) const noexcept {
  if (const Lane* lane = lane_at(tracking_.lanes, x, y); lane != nullptr) {
    heading = lane->heading_deg * kDeg;
    return true;
  }
  return learned_lanes_.heading_at(x, y, heading);
}

bool Tracker::travel_direction_along(double x, double y, double axis, double& heading) const noexcept {
  // Outside every lane (a junction box): the nearest lane that runs along
  // the box's axis, within tracking.lane_reach.
  if (tracking_.lane_reach <= 0.0) return false;
  if (const Lane* lane = lane_along(tracking_.lanes, x, y, axis, tracking_.lane_reach, 30.0 * kDeg); lane != nullptr) {
    heading = lane->heading_deg * kDeg;
    return true;
  }
  return learned_lanes_.heading_along(x, y, axis, tracking_.lane_reach, heading);
}

void Tracker::publish_heading(Track& t) const noexcept {
  const double speed = rt::norm2d(t.x(2), t.x(3));
  const bool on_foot = t.cylinder || argmax_class(t.cls_smoothed) == ObjectClass::kPedestrian;
  // On foot and standing, young: nothing known yet, the state's (the paper's 0 deg, or its lane's).
  const bool walking = on_foot && tracking_.walking_heading_speed > 0.0;
  if (walking && speed > tracking_.walking_heading_speed) {
    t.heading_out = std::atan2(t.x(3), t.x(2));
  } else if (!walking || t.age_frames <= 1) {
    t.heading_out = t.x(4);
  }
}

void Tracker::refresh(Track& t, double now) noexcept {
  ++t.age_frames;
  publish_heading(t);
  const double l = t.dims[0].mean(), w = t.dims[1].mean();
  HistorySample s;
  s.t = now;
  s.associated = t.associated;
  s.aspect = t.meas_aspect;
  s.volume = t.meas_volume;
  s.vx = t.x(2);
  s.vy = t.x(3);
  s.yaw_rate = t.x(5);
  t.history.push(s);
  t.existence = existence(tracking_, t.age_frames, t.history).p;
  if (tracking_.evidence_existence) {
    if (!t.associated && !out_of_view(t)) t.evidence = std::max(t.evidence - tracking_.evidence_miss, -tracking_.evidence_max);
    t.existence = std::max(t.existence, logistic(t.evidence));
  }
  confirm(t);
  const bool speed_known = t.assoc_frames >= static_cast<std::uint32_t>(tracking_.heading_align_frames);
  const double speed = rt::norm2d(t.x(2), t.x(3));
  // The length is a lower bound when only the front or the back is seen:
  // moving along the line of sight (then the classes' min_speed applies
  // too), standing in a lane that runs along it (a motorcycle waiting at the
  // junction, pointing at the pole: its speed says nothing of its class), or
  // cut by the view in the last measurement (the range limit, the blind zone
  // under the pole, a sparsely sampled far top).
  const double range = rt::norm2d(t.x(0), t.x(1));
  const auto along_line_of_sight = [&](double dx, double dy) {  // (dx, dy) a unit direction
    return tracking_.hidden_length_angle_deg > 0.0 && range > 1e-6 &&
           std::abs(t.x(0) * dx + t.x(1) * dy) / range >= std::cos(tracking_.hidden_length_angle_deg * kDeg);
  };
  const bool moving_along =
      speed_known && speed > 0.0 && speed >= tracking_.hidden_length_speed && along_line_of_sight(t.x(2) / speed, t.x(3) / speed);
  bool standing_along = false;
  if (!moving_along && standing(t)) {
    if (double h = 0.0; travel_direction(t.x(0), t.x(1), h)) standing_along = along_line_of_sight(std::cos(h), std::sin(h));
  }
  const bool cut = tracking_.cut_length_lower_bound && t.length_cut;
  t.cls = classify(tracking_, l, t.dims[0].stddev(), w, t.dims[1].stddev(), speed_known ? speed : -1.0, t.dims[2].mean(),
                   t.dims[2].stddev(), moving_along || standing_along || cut, moving_along);
  smooth_classes(t.cls_smoothed, t.cls, tracking_.class_smoothing);
}

void Tracker::birth(const Detection& d, double now) noexcept {
  Track t;
  t.id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;  // 0 is never an id
  // The fit gives the axis, not the direction (yaw in [0°, 180°), w <= l):
  // a box born in a lane takes the lane's heading (the side along it is l),
  // elsewhere that of the nearest lane along its axis, or else pointing away
  // from the sensor (the fit's [0°, 180°) is the paper's convention; see
  // tracking.birth_away_from_sensor). A cylinder is born at the paper's 0°,
  // or along its lane.
  Box2 b = d.box;
  double ref = 0.0, near = 0.0;
  if (travel_direction(b.x, b.y, ref)) {
    if (d.cylinder) {
      b.yaw = ref;
    } else {
      const int k = quadrant_to(b.yaw, ref);
      b.yaw += k * kHalfPi;
      if (k % 2 == 1) std::swap(b.l, b.w);
    }
  } else if (!d.cylinder && travel_direction_along(b.x, b.y, b.yaw, near)) {
    if (std::cos(b.yaw - near) < 0.0) b.yaw += kPi;  // the direction only: the axis is the fit's
  } else if (!d.cylinder && tracking_.birth_away_from_sensor && std::cos(b.yaw - std::atan2(b.y, b.x)) < 0.0) {
    b.yaw += kPi;  // away from the sensor (tracking.birth_away_from_sensor)
  }
  t.x << b.x, b.y, 0.0, 0.0, wrap_angle(b.yaw), 0.0;  // paper: v = 0, ω = 0
  t.heading_out = t.x(4);
  t.P.setZero();
  const double ps = tracking_.init_pos_std, vs = tracking_.init_vel_std;
  const double ys = tracking_.init_yaw_std_deg * kDeg, ws = tracking_.init_yaw_rate_std;
  t.P.diagonal() << ps * ps, ps * ps, vs * vs, vs * vs, ys * ys, ws * ws;
  for (int i = 0; i < 3; ++i) t.dims[static_cast<std::size_t>(i)].reset(dim_model(i));
  const double sd = tracking_.dim_meas_std;
  t.dims[0].update(b.l, sd, dim_model(0));
  t.dims[1].update(b.w, sd, dim_model(1));
  t.dims[2].update(d.height, sd, dim_model(2));
  t.z = 0.5 * t.dims[2].mean();
  t.cls = {};
  t.cls[static_cast<std::size_t>(ObjectClass::kOther)] = 1.0;  // paper: {0, 0, 0, 0, 0, 1}
  // The smoothed class starts undecided (uniform), not at "other": the
  // paper's initial vector says "not classified yet", and starting the
  // memory there would publish "other" for the first second of every track.
  t.cls_smoothed.fill(1.0 / static_cast<double>(t.cls_smoothed.size()));
  t.existence = 0.5;  // paper: undecided
  t.evidence = std::clamp(logit(tracking_.evidence_prior) + evidence_of(b.l, b.w, d.height, d.num_points),
                          -tracking_.evidence_max, tracking_.evidence_max);
  if (tracking_.evidence_existence) t.existence = std::max(t.existence, logistic(t.evidence));
  t.birth_t = now;
  t.last_update_t = now;
  t.age_frames = 1;
  t.assoc_frames = 1;
  t.num_points = d.num_points;
  t.cylinder = d.cylinder;
  t.associated = true;
  HistorySample s;
  s.t = now;
  s.associated = true;
  t.meas_aspect = b.w > 1e-3 ? b.l / b.w : 0.0;
  t.meas_l = t.seen_l = b.l;
  t.meas_w = t.seen_w = b.w;
  t.meas_volume = b.l * b.w * d.height;
  confirm(t);
  s.aspect = t.meas_aspect;
  s.volume = t.meas_volume;
  t.history.push(s);
  tracks_.push_back(t);
}

bool Tracker::standing(const Track& t) const noexcept {
  return t.assoc_frames >= static_cast<std::uint32_t>(tracking_.heading_align_frames) &&
         rt::norm2d(t.x(2), t.x(3)) < tracking_.heading_align_speed;
}

Box2 Tracker::seen_box(Box2 b, const Track& t) noexcept {
  // A length completed from the class prior reaches into what the view
  // hides: the part that can show points is what the last detection showed,
  // from the seen end (the centre stands for the completed box).
  if (t.prior_length <= 0.0) return b;
  b.l = std::min(t.meas_l, t.prior_length);
  const double back = 0.5 * (t.prior_length - b.l) * t.prior_dir;
  b.x -= back * std::cos(b.yaw);
  b.y -= back * std::sin(b.yaw);
  return b;
}

Box2 Tracker::box_of(const Track& t) const noexcept {
  // A young grid's mean is pulled towards d_max by its uninformed prior (a
  // 0.6 m pedestrian reads 2.5 m after one update): until a side is settled,
  // the box that was measured stands for it.
  const double settled = tracking_.dim_settled_std;
  // A length completed from the class prior (cut by the view, never seen
  // whole) is at least that.
  const double l = std::max(t.dims[0].stddev() < settled ? t.dims[0].mean() : t.meas_l, t.prior_length);
  const double w = t.dims[1].stddev() < settled ? t.dims[1].mean() : t.meas_w;
  return {t.x(0), t.x(1), t.x(4), l, w};
}

void Tracker::mark_duplicates() noexcept {
  // Two tracks on one object (fragments of a far or partly seen vehicle born
  // before its box had grown): a track whose centre lies inside the box of
  // another track is a fragment of that object; two real objects cannot
  // overlap that much. When both centres lie inside the other's box, the
  // older track keeps the identity (the project's addition).
  // (The parts seen: a length completed from the class prior reaches into what the view hides.)
  const auto centre_inside = [this](const Track& a, const Track& b_track) noexcept {
    const Box2 b = seen_box(box_of(b_track), b_track), ab = seen_box(box_of(a), a);
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    const double dx = ab.x - b.x, dy = ab.y - b.y;
    return std::abs(dx * c + dy * s) <= 0.5 * b.l && std::abs(-dx * s + dy * c) <= 0.5 * b.w;
  };
  // Moving alike, right behind the other along the motion, in line.
  const auto one_body = [this](const Track& a, const Track& b) noexcept {
    if (tracking_.duplicate_in_line_gap <= 0.0) return false;
    // People walk in line closer than that: two pedestrians are two bodies.
    if (argmax_class(a.cls_smoothed) == ObjectClass::kPedestrian && argmax_class(b.cls_smoothed) == ObjectClass::kPedestrian)
      return false;
    const auto settled = static_cast<std::uint32_t>(tracking_.heading_align_frames);
    if (a.assoc_frames < settled || b.assoc_frames < settled) return false;
    const RelativeMotion r = relative_motion({a.x(0), a.x(1), a.x(2), a.x(3)}, {b.x(0), b.x(1), b.x(2), b.x(3)});
    if (r.speed < tracking_.hidden_length_speed || r.dv >= tracking_.duplicate_same_motion) return false;
    const Box2 ba = box_of(a), bb = box_of(b);
    if (r.lateral > 0.5 * std::max(ba.w, bb.w)) return false;
    return r.along - 0.5 * (ba.l + bb.l) <= tracking_.duplicate_in_line_gap;
  };
  // Two parts of one standing vehicle (roof rows a beam spacing apart, its
  // side hidden by a neighbour): standing in line, near end to end, and one
  // vehicle long together (detection.standing_join_*). Not pedestrians.
  const auto standing_parts = [this](const Track& a, const Track& b) noexcept {
    if (detection_.standing_join_gap <= 0.0 || !standing(a) || !standing(b)) return false;
    if (argmax_class(a.cls_smoothed) == ObjectClass::kPedestrian || argmax_class(b.cls_smoothed) == ObjectClass::kPedestrian)
      return false;
    const Box2 ba = box_of(a), bb = box_of(b);
    const double c = std::cos(bb.yaw), s = std::sin(bb.yaw);
    const double dx = a.x(0) - b.x(0), dy = a.x(1) - b.x(1);
    const double along = std::abs(dx * c + dy * s), lateral = std::abs(-dx * s + dy * c);
    if (lateral > 0.5 * std::max(ba.w, bb.w)) return false;
    const double half = 0.5 * (ba.l + bb.l);
    return along - half <= detection_.standing_join_gap && along + half <= detection_.standing_join_length;
  };
  const std::size_t nt = tracks_.size();
  duplicate_.assign(nt, 0);
  for (std::size_t i = 0; i < nt; ++i) {
    const Track& a = tracks_[i];
    for (std::size_t j = 0; j < nt && duplicate_[i] == 0; ++j) {
      const Track& b = tracks_[j];
      if (j == i || duplicate_[j] != 0) continue;
      if (centre_inside(a, b)) {
        const bool older = b.assoc_frames > a.assoc_frames || (b.assoc_frames == a.assoc_frames && b.id < a.id);
        if (!centre_inside(b, a) || older) duplicate_[i] = 1;
      } else if (one_body(a, b) || standing_parts(a, b)) {
        const bool larger = b.num_points > a.num_points || (b.num_points == a.num_points && b.id < a.id);
        if (larger) duplicate_[i] = 1;
      }
    }
  }
}

void Tracker::remember(const Track& t, double now) noexcept {
  if (tracking_.reid_max_gap <= 0.0 || t.assoc_frames < static_cast<std::uint32_t>(tracking_.reid_min_associations)) return;
  LostTrack l{t, now};
  if (lost_.size() < lost_.capacity()) {
    lost_.push_back(l);
    return;
  }
  // Full: the one lost longest gives way.
  auto oldest = std::min_element(lost_.begin(), lost_.end(), [](const LostTrack& a, const LostTrack& b) {
    return a.track.last_update_t < b.track.last_update_t;
  });
  *oldest = l;
}

bool Tracker::revive(const Detection& d, double now, TrackerStats& stats) noexcept {
  // The box's sides (the fit's l >= w, cylinders l = w = diameter) against
  // the lost track's, and its centre inside the lost track's box predicted at
  // constant velocity, grown with the time it has been unseen.
  const double d_long = std::max(d.box.l, d.box.w), d_short = std::min(d.box.l, d.box.w);
  std::size_t best = lost_.size();
  double best_dist = 0.0;
  for (std::size_t k = 0; k < lost_.size(); ++k) {
    const Track& t = lost_[k].track;
    const double unseen = now - t.last_update_t;
    const double dt = now - lost_[k].state_t;
    const double l = t.dims[0].mean(), w = t.dims[1].mean();
    if (d_long > std::max(l, w) + tracking_.reid_size_margin || d_short > std::min(l, w) + tracking_.reid_size_margin) continue;
    const double dx = d.box.x - (t.x(0) + t.x(2) * dt), dy = d.box.y - (t.x(1) + t.x(3) * dt);
    const double c = std::cos(t.x(4)), s = std::sin(t.x(4));
    const double m = tracking_.reid_margin + tracking_.reid_margin_rate * unseen;
    const double m_along = m + tracking_.reid_speed_fraction * rt::norm2d(t.x(2), t.x(3)) * unseen;
    if (std::abs(dx * c + dy * s) > 0.5 * l + m_along || std::abs(-dx * s + dy * c) > 0.5 * w + m) continue;
    const double dist = rt::norm2d(dx, dy);
    if (best == lost_.size() || dist < best_dist) {
      best = k;
      best_dist = dist;
    }
  }
  if (best == lost_.size()) return false;
  Track t = lost_[best].track;
  const double dt = now - lost_[best].state_t;
  lost_[best] = lost_.back();
  lost_.pop_back();
  predict(t, dt, now);
  update(t, d, measure(t, d), stats);
  t.last_update_t = now;
  refresh(t, now);
  tracks_.push_back(t);
  ++stats.reidentified;
  return true;
}

bool Tracker::overlaps_track(const Box2& b) const noexcept {
  // Tracks born earlier in this frame are in tracks_ too: of several
  // overlapping unassociated boxes only the first in the detector's order
  // starts a track.
  return std::any_of(tracks_.begin(), tracks_.end(),
                     [&](const Track& t) { return boxes_overlap(box_of(t), b, tracking_.birth_overlap_margin); });
}

void Tracker::write(const Track& t, double now, TrackedObject& o) const noexcept {
  o = TrackedObject{};
  o.id = t.id;
  for (int i = 0; i < 6; ++i) o.state[static_cast<std::size_t>(i)] = t.x(i);
  o.state[4] = t.heading_out;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) o.covariance[static_cast<std::size_t>(r * 6 + c)] = t.P(r, c);
  }
  o.z = t.z;
  for (std::size_t i = 0; i < 3; ++i) {
    o.dims[i] = t.dims[i].mean();
    o.dims_std[i] = t.dims[i].stddev();
  }
  // A length completed from the class prior: the centre stands for that length.
  o.dims[0] = std::max(o.dims[0], t.prior_length);
  o.existence = t.existence;
  o.confirmed = t.confirmed;
  o.class_probs = t.cls;
  o.class_smoothed = t.cls_smoothed;
  o.object_class = argmax_class(t.cls_smoothed);
  o.age_s = now - t.birth_t;
  o.since_update_s = now - t.last_update_t;
  o.num_points = t.num_points;
  o.age_frames = t.age_frames;
}

void Tracker::step(const PointCloud& object_points, std::int64_t stamp_ns, ObjectList& out, TrackerStats& stats) noexcept {
  // The paper's figure "overview", one stage a call.
  stats = {};
  out.sensor_stamp_ns = stamp_ns;
  out.objects.clear();
  double dt = 0.0;
  const double now = advance_time(stamp_ns, dt, stats);
  if (!restore_.empty()) adopt_restored(now);
  predict_tracks(dt, now);
  detect(object_points, stats);
  associate(stats);
  update_tracks(now, stats);  // measure, then update state, dimensions, existence and class
  delete_tracks(now, stats);
  initiate_tracks(now, stats);
  publish(now, out, stats);
}

double Tracker::advance_time(std::int64_t stamp_ns, double& dt, TrackerStats& stats) noexcept {
  // --- Time (see the header): never a negative dt.
  if (have_stamp_) {
    const std::int64_t d_ns = stamp_ns - last_ns_;
    if (d_ns < 0 || static_cast<double>(d_ns) * 1e-9 > tracking_.max_dt) {
      reset();
      ++stats.time_resets;
    } else {
      dt = static_cast<double>(d_ns) * 1e-9;
    }
  }
  if (!have_stamp_) {
    have_stamp_ = true;
    t0_ns_ = stamp_ns;
  }
  last_ns_ = stamp_ns;
  return static_cast<double>(stamp_ns - t0_ns_) * 1e-9;  // [s] since the first frame
}

void Tracker::predict_tracks(double dt, double now) noexcept {
  // --- Predict every track to the frame's time, and hand its box to the detector.
  hints_.clear();
  for (Track& t : tracks_) {
    predict(t, dt, now);
    t.associated = false;
    t.held = false;
    TrackHint h;
    h.box = seen_box({t.x(0), t.x(1), t.x(4), t.dims[0].mean(), t.dims[1].mean()}, t);
    const auto ped = static_cast<std::size_t>(ObjectClass::kPedestrian);
    const ObjectClass cls = argmax_class(t.cls_smoothed);
    h.cylinder = cls == ObjectClass::kPedestrian && t.cls_smoothed[ped] > 0.5;
    h.vehicle = cls == ObjectClass::kCar || cls == ObjectClass::kTruck || cls == ObjectClass::kMotorcycle;
    h.num_points = t.num_points;
    // The last measured box is the least the object covers: a box coming
    // into view grows faster than its grid (fragments are merged against it).
    h.reach = h.box;
    h.reach.l = std::max(h.box.l, t.meas_l);
    h.reach.w = std::max(h.box.w, t.meas_w);
    h.moving = t.assoc_frames >= static_cast<std::uint32_t>(tracking_.heading_align_frames) &&
               rt::norm2d(t.x(2), t.x(3)) > tracking_.heading_align_speed;
    h.standing = standing(t);
    h.settled = t.dims[0].stddev() < tracking_.dim_settled_std && t.dims[1].stddev() < tracking_.dim_settled_std;
    h.vx = t.x(2);
    h.vy = t.x(3);
    hints_.push_back(h);
  }
}

void Tracker::detect(const PointCloud& object_points, TrackerStats& stats) noexcept {
  // --- Detect: cluster, merge into predicted boxes (A_a), fit.
  DetectorStats ds;
  detector_.detect(object_points, hints_, detections_, ds);
  stats.clusters = ds.clusters;
  stats.detections = ds.detections;
  stats.huge_clusters = ds.huge_clusters;
  stats.cases[static_cast<std::size_t>(MeasurementCase::kPersonGroup)] = ds.person_groups;
}

Tracker::SizeLimit Tracker::size_limit(const Track& t) const noexcept {
  // A road user on foot or on a bike is no larger than its class: a box far
  // beyond its prior belongs to something else (a car passing the pedestrian).
  SizeLimit lim;
  if (tracking_.class_gate_sigma <= 0.0) return lim;
  const ObjectClass cls = argmax_class(t.cls_smoothed);
  if (cls != ObjectClass::kPedestrian && cls != ObjectClass::kCyclist) return lim;
  if (t.cls_smoothed[static_cast<std::size_t>(cls)] < tracking_.class_gate_min_prob) return lim;
  const ClassPrior& p = tracking_.class_priors[static_cast<std::size_t>(cls)];
  lim.longer = p.length_mean + tracking_.class_gate_sigma * p.length_std;
  lim.shorter = p.width_mean + tracking_.class_gate_sigma * p.width_std;
  return lim;
}

bool Tracker::SizeLimit::admits(const Detection& d) const noexcept {
  // (A cylinder's l and w are its diameter.)
  return std::max(d.box.l, d.box.w) <= longer && std::min(d.box.l, d.box.w) <= shorter;
}

void Tracker::associate(TrackerStats& stats) noexcept {
  // --- Associate: A_a from the merging, then a gated Hungarian on the rest (A_b).
  const std::size_t nt = tracks_.size(), nd = detections_.size();
  track_det_.assign(nt, -1);
  det_track_.assign(nd, -1);
  for (std::size_t j = 0; j < nd; ++j) {
    const std::int32_t ti = detections_[j].track;
    if (ti >= 0 && static_cast<std::size_t>(ti) < nt && track_det_[static_cast<std::size_t>(ti)] < 0 &&
        size_limit(tracks_[static_cast<std::size_t>(ti)]).admits(detections_[j])) {
      track_det_[static_cast<std::size_t>(ti)] = static_cast<std::int32_t>(j);
      det_track_[j] = ti;
      ++stats.associated_box;
    }
  }
  rows_.clear();
  cols_.clear();
  for (std::size_t i = 0; i < nt; ++i) {
    if (track_det_[i] < 0) rows_.push_back(i);
  }
  for (std::size_t j = 0; j < nd; ++j) {
    if (det_track_[j] < 0 && !detections_[j].radial_line) cols_.push_back(j);  // a radial line alone is no object
  }
  if (!rows_.empty() && !cols_.empty()) {
    constexpr double kAxisRatio = 1.2;  // a box this much longer than wide has an axis to move along
    cost_.resize(rows_.size() * cols_.size());
    bool any = false;
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const Track& t = tracks_[rows_[r]];
      // A young track (velocity not trusted yet) with an axis (longer than
      // wide) does not jump across it: no vehicle moves sideways by more
      // than young_lateral_gate in a frame (tracking.young_lateral_gate).
      const bool lateral_gate = tracking_.young_lateral_gate > 0.0 &&
                                t.assoc_frames < static_cast<std::uint32_t>(tracking_.heading_align_frames) &&
                                t.dims[0].mean() > kAxisRatio * t.dims[1].mean();
      const double cy = std::cos(t.x(4)), sy = std::sin(t.x(4));
      // Where its detection is expected: the centre of the part that shows points.
      const Box2 seen = seen_box(box_of(t), t);
      const SizeLimit limit = size_limit(t);
      for (std::size_t c = 0; c < cols_.size(); ++c) {
        const Box2& b = detections_[cols_[c]].box;
        const double dist = rt::norm2d(b.x - seen.x, b.y - seen.y);
        bool ok = dist <= tracking_.gate_distance && limit.admits(detections_[cols_[c]]);
        if (ok && lateral_gate) ok = std::abs(-(b.x - seen.x) * sy + (b.y - seen.y) * cy) <= tracking_.young_lateral_gate;
        any = any || ok;
        cost_[r * cols_.size() + c] = ok ? dist : kGatedCost;
      }
    }
    row_to_col_.resize(rows_.size());
    if (any && hungarian_.solve(cost_, rows_.size(), cols_.size(), row_to_col_)) {
      for (std::size_t r = 0; r < rows_.size(); ++r) {
        const int c = row_to_col_[r];
        if (c < 0 || cost_[r * cols_.size() + static_cast<std::size_t>(c)] > tracking_.gate_distance)
          continue;  // gating at c_max
        track_det_[rows_[r]] = static_cast<std::int32_t>(cols_[static_cast<std::size_t>(c)]);
        det_track_[cols_[static_cast<std::size_t>(c)]] = static_cast<std::int32_t>(rows_[r]);
        ++stats.associated_hungarian;
      }
    }
  }
}

void Tracker::update_tracks(double now, TrackerStats& stats) noexcept {
  const std::size_t nt = tracks_.size();
  // --- Update state, dimensions, existence and class.
  for (std::size_t i = 0; i < nt; ++i) {
    Track& t = tracks_[i];
    const Detection* d = track_det_[i] >= 0 ? &detections_[static_cast<std::size_t>(track_det_[i])] : nullptr;
    if (hold_in_background(t, d, now, stats)) {
      // held where it stands (tracking.background_hold)
    } else if (d != nullptr) {
      update(t, *d, measure(t, *d), stats);
      t.last_update_t = now;
      // Traffic teaches the directions of travel: a confirmed track whose
      // velocity is trusted votes in each cell it passes (tracking.learned_lanes).
      if (t.confirmed && t.assoc_frames >= static_cast<std::uint32_t>(tracking_.heading_align_frames)) {
        const double behind = rt::norm2d(t.x(2), t.x(3)) * (now - t.birth_t);
        learned_lanes_.observe(t.x(0), t.x(1), t.x(2), t.x(3), behind, t.lane_cell);
      }
    }
    refresh(t, now);
  }
}

void Tracker::delete_tracks(double now, TrackerStats& stats) noexcept {
  const std::size_t nt = tracks_.size();
  // --- Delete tracks unobserved for longer than t_delete(p), and duplicates.
  mark_duplicates();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < nt; ++i) {
    Track& t = tracks_[i];
    double t_del = delete_time(tracking_, map_zone(tracking_.areas, t.x(0), t.x(1)));
    const bool left_view = tracking_.delete_out_of_view && !t.associated && out_of_view(t);
    if (left_view) t_del = 0.0;
    if (now - t.last_update_t > t_del + 1e-9 || duplicate_[i] != 0) {
      ++stats.deletions;
      stats.duplicates += duplicate_[i];
      if (duplicate_[i] == 0 && !left_view) remember(t, now);
      continue;
    }
    if (kept != i) tracks_[kept] = t;
    ++kept;
  }
  tracks_.resize(kept);  // shrinking only: no allocation
}

void Tracker::initiate_tracks(double now, TrackerStats& stats) noexcept {
  const std::size_t nd = detections_.size();
  // --- Initiate tracks from unassociated detections, except in occluded
  // areas; a box where a lost track is predicted takes that track back.
  std::size_t lost_kept = 0;
  for (std::size_t k = 0; k < lost_.size(); ++k) {
    if (now - lost_[k].track.last_update_t > tracking_.reid_max_gap + 1e-9) continue;
    if (lost_kept != k) lost_[lost_kept] = lost_[k];
    ++lost_kept;
  }
  lost_.resize(lost_kept);  // shrinking only
  for (std::size_t j = 0; j < nd; ++j) {
    if (det_track_[j] >= 0) continue;
    const Detection& d = detections_[j];
    if (d.radial_line || d.carved) {
      ++stats.births_suppressed;
      continue;
    }
    if (map_zone(tracking_.areas, d.box.x, d.box.y) == MapZone::kOccluded || tracks_.size() >= tracks_.capacity()) {
      ++stats.births_refused;
      continue;
    }
    if (overlaps_track(d.box)) {  // a fragment of a tracked object, or of one born this frame
      ++stats.births_suppressed;
      continue;
    }
    if (revive(d, now, stats)) continue;
    birth(d, now);
    ++stats.births;
  }
}

void Tracker::publish(double now, ObjectList& out, TrackerStats& stats) const noexcept {
  // --- Output.
  if (out.objects.capacity() < tracks_.capacity()) out.objects.reserve(tracks_.capacity());  // first call only
  for (const Track& t : tracks_) {
    stats.confirmed += t.confirmed ? 1U : 0U;
    if (t.existence < tracking_.publish_min_existence) continue;                                    // hidden, kept internally
    if (t.assoc_frames < static_cast<std::uint32_t>(tracking_.publish_min_associations)) continue;  // too young
    if (!t.confirmed && !tracking_.publish_tentative) continue;                                     // tentative, kept internally
    out.objects.emplace_back();
    write(t, now, out.objects.back());
  }
  stats.tracks = static_cast<std::uint32_t>(tracks_.size());
}

bool Tracker::hold_in_background(Track& t, const Detection* d, double now, TrackerStats& stats) const noexcept {
  if (!tracking_.background_hold || background_ == nullptr || background_->empty() || !t.confirmed || !standing(t)) {
    return false;
  }
  const ObjectClass cls = argmax_class(t.cls_smoothed);
  if (cls != ObjectClass::kCar && cls != ObjectClass::kTruck && cls != ObjectClass::kMotorcycle) return false;
  // The background's returns in the track's box, grown by the margin.
  const Box2 b = box_of(t);
  const double m = tracking_.background_hold_margin;
  const float hl = static_cast<float>(0.5 * b.l + m), hw = static_cast<float>(0.5 * b.w + m);
  const float top = static_cast<float>(t.dims[2].mean() + m);
  const float cx = static_cast<float>(b.x), cy = static_cast<float>(b.y);
  const float c = static_cast<float>(std::cos(b.yaw)), sn = static_cast<float>(std::sin(b.yaw));
  const float reach2 = hl * hl + hw * hw;
  const float* xs = background_->x.data();
  const float* ys = background_->y.data();
  const float* zs = background_->z.data();
  std::size_t inside = 0;
  for (std::size_t k = 0, n = background_->size(); k < n; ++k) {
    const float dx = xs[k] - cx, dy = ys[k] - cy;
    if (dx * dx + dy * dy > reach2 || zs[k] > top) continue;
    const float u = dx * c + dy * sn, v = dy * c - dx * sn;
    inside += (std::fabs(u) <= hl && std::fabs(v) <= hw) ? 1U : 0U;
  }
  if (inside < static_cast<std::size_t>(tracking_.background_hold_min_points)) return false;
  if (d != nullptr) {
    // A detection within the box is a part of the vehicle (the rim of a
    // vehicle being learned, noise). One reaching out of it is the vehicle
    // driving off once the box has lost half of the background returns it
    // held (its old place is seen through); before, something passing by
    // that the detector merged into the box.
    const double dc = std::cos(d->box.yaw), ds = std::sin(d->box.yaw);
    bool within = true;
    for (int corner = 0; corner < 4 && within; ++corner) {
      const double a = (corner & 1) != 0 ? 0.5 * d->box.l : -0.5 * d->box.l;
      const double e = (corner & 2) != 0 ? 0.5 * d->box.w : -0.5 * d->box.w;
      const double dx = d->box.x + a * dc - e * ds - b.x, dy = d->box.y + a * ds + e * dc - b.y;
      within = std::abs(dx * c + dy * sn) <= hl && std::abs(dy * c - dx * sn) <= hw;
    }
    if (!within && 2U * inside < t.held_points) return false;
  } else {
    t.held_points = static_cast<std::uint32_t>(inside);
  }
  // Still there, now part of the background: observed where it stands.
  t.x(2) = 0.0;
  t.x(3) = 0.0;
  t.x(5) = 0.0;
  t.associated = true;
  t.held = true;
  t.last_update_t = now;
  ++stats.cases[static_cast<std::size_t>(MeasurementCase::kBackgroundHeld)];
  return true;
}

void Tracker::held_tracks(std::vector<HeldTrack>& out) const {
  out.clear();
  for (const Track& t : tracks_) {
    if (!t.held) continue;
    const Box2 b = box_of(t);
    out.push_back({b.x, b.y, b.yaw, b.l, b.w, t.dims[2].mean(), t.cls_smoothed});
  }
}

void Tracker::adopt_restored(double now) noexcept {
  // Born as from a detection, then given what was known: confirmed, its
  // classes, standing. Its last update lies in the past: a track that is
  // neither held nor updated in this step is deleted at its end.
  const auto frames = static_cast<std::uint32_t>(std::max(tracking_.heading_align_frames, tracking_.publish_min_associations));
  for (const HeldTrack& h : restore_) {
    if (tracks_.size() >= tracks_.capacity()) break;
    Detection d;
    d.box = {h.x, h.y, h.yaw, h.l, h.w};
    d.height = h.h;
    d.num_points = static_cast<std::uint32_t>(tracking_.background_hold_min_points);
    birth(d, now);
    Track& t = tracks_.back();
    t.x(4) = wrap_angle(h.yaw);  // as it was (birth may turn it to a lane)
    t.cls = h.cls;
    t.cls_smoothed = h.cls;
    t.assoc_frames = std::max<std::uint32_t>(frames, 1U);
    t.evidence = tracking_.evidence_max;
    t.existence = 1.0;
    t.confirmed = true;
    t.last_update_t = now - 1e6;
  }
  restore_.clear();
}

}  // namespace rt
