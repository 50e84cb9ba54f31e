// Motion cases of the tracker: rolling shutter, partial visibility, turning.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "track/observer_scene.hpp"
#include "tracker_rig.hpp"
#include "track/tracker.hpp"

using rt::PointCloud;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kFrameNs = 100'000'000;

// Appends the points of `b` that `seen(x, y, z)` lets through (the view's
// edge, or an object passing in front, hides the rest); `scratch` holds the
// whole box. Returns how many points were hidden.
template <class Seen>
std::size_t add_box_seen(PointCloud& pc, PointCloud& scratch, const rt::test::SceneBox& b, std::mt19937& rng, Seen seen) {
  scratch.clear();
  rt::test::add_box(scratch, b, rng);
  std::size_t hidden = 0;
  for (std::size_t i = 0; i < scratch.size(); ++i) {
    if (seen(scratch.x[i], scratch.y[i], scratch.z[i])) {
      pc.push_back(scratch.x[i], scratch.y[i], scratch.z[i]);
    } else {
      ++hidden;
    }
  }
  return hidden;
}
}  // namespace

TEST_CASE("Tracker: the rolling shutter offset is compensated with the track's velocity", "[track][motion]") {
  // The car's points are taken 40 ms after the stamp: they show it 0.4 m further on.
  rt::test::TrackerRig rig(4);
  auto& [tracker, rng, pc, out, st] = rig;
  const double v = 10.0, dt_points = 0.040;
  double err = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double t = k * 0.1;
    pc.clear();
    rt::test::add_box(pc, {6.0 + v * (t + dt_points), -4.0, 0.0, 4.5, 1.8, 1.5}, rng, 0.1, 0.02, 1.0, 0.3, 40'000'000U);
    tracker.step(pc, 2'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    err = out.objects[0].state[0] - (6.0 + v * t);  // the position at the stamp
  }
  INFO("along-track error at the stamp " << err);
  CHECK(std::abs(err) < 0.12);  // uncompensated it would be 0.4 m
}

TEST_CASE("Tracker: a car leaving the field of view keeps its size and a centre beyond the visible part", "[track][motion]") {
  rt::test::TrackerRig rig(5);
  auto& [tracker, rng, pc, out, st] = rig;
  double worst = 0.0, worst_len = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double x = 8.0 + 0.5 * k;  // 5 m/s
    pc.clear();
    // Fully visible for 2 s, then its front half is cut off (the FOV edge, or
    // an occluder): the side shows half its length, the rear stays whole.
    PointCloud all;
    add_box_seen(pc, all, {x, 6.0, 0.0, 4.5, 1.8, 1.5}, rng, [&](float px, float, float) { return k < 20 || px <= x; });
    tracker.step(pc, 3'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    if (k >= 22) {
      worst = std::max(worst, std::hypot(out.objects[0].state[0] - x, out.objects[0].state[1] - 6.0));
      worst_len = std::max(worst_len, std::abs(out.objects[0].dims[0] - 4.5));
    }
  }
  INFO("worst centre error " << worst << " m, worst length error " << worst_len << " m");
  CHECK(worst < 0.35);     // the measured half box alone would be ~1.1 m off
  CHECK(worst_len < 0.5);  // the length does not collapse to the visible half at once
}

TEST_CASE("Tracker: a turning car's heading and yaw rate follow the turn", "[track][motion]") {
  rt::test::TrackerRig rig(6);
  auto& [tracker, rng, pc, out, st] = rig;
  const double R = 15.0, v = 6.0, w = v / R;  // 0.4 rad/s
  double yaw_err = 0.0, rate_err = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double t = k * 0.1;
    const double a = -0.5 * kPi + w * t;  // on a circle about (10, 18) starting at (10, 3), counter-clockwise
    const double x = 10.0 + R * std::cos(a), y = 18.0 + R * std::sin(a);
    pc.clear();
    rt::test::add_box(pc, {x, y, a + 0.5 * kPi, 4.5, 1.8, 1.5}, rng);
    tracker.step(pc, 4'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    if (k >= 25) {
      yaw_err = std::max(yaw_err, std::abs(std::remainder(out.objects[0].state[4] - (a + 0.5 * kPi), 2.0 * kPi)));
      rate_err = std::max(rate_err, std::abs(out.objects[0].state[5] - w));
    }
  }
  INFO("worst heading error " << yaw_err * 180.0 / kPi << " deg, worst yaw rate error " << rate_err << " rad/s");
  CHECK(yaw_err < 4.0 * kPi / 180.0);
  CHECK(rate_err < 0.15);
}

namespace {
// A tracker that knows the default mounting's view (30 m, 120 deg, +-45 deg
// beams, the blind zone under the pole), fed only the points of a box that
// the sensor sees.
struct PoleRig {
  rt::ViewLimits view = rt::make_view_limits(rt::MountingConfig{}, 0.3, 30.0, 120.0, -45.0, 45.0, 0.71);
  rt::Tracker tracker;
  std::mt19937 rng;
  PointCloud all, pc;
  rt::ObjectList out;
  rt::TrackerStats st;

  PoleRig(const rt::TrackingConfig& tc, unsigned seed) : tracker({}, rt::test::from_birth(tc), 20000, view), rng(seed) {}
  // One frame of `b`; returns how many of its points the sensor does not see.
  std::size_t step(const rt::test::SceneBox& b, int k) {
    pc.clear();
    const std::size_t hidden = add_box_seen(pc, all, b, rng, [this](float x, float y, float z) { return view.visible(x, y, z); });
    tracker.step(pc, 5'000'000'000LL + k * kFrameNs, out, st);
    return hidden;
  }
};
}  // namespace

namespace {
// A 10 m truck drives toward the pole and under it (6 m/s along -x); only the
// points the sensor sees are kept. Returns the worst centre error while its
// rear is 2.5 to 8 m from the pole: its front is then in the blind zone under
// the pole, and so is the top just beyond its real rear, so both ends of the
// visible part count as cut by the view.
double truck_under_the_pole(double end_agreement) {
  rt::TrackingConfig tc;
  tc.end_agreement = end_agreement;
  PoleRig rig(tc, 51);
  double worst = 0.0;
  for (int k = 0; k < 45; ++k) {
    const double x = 24.0 - 0.6 * k;
    rig.step({x, 1.8, kPi, 10.0, 2.5, 3.8}, k);
    const double rear = x + 5.0;
    if (rear < 2.5 || rear > 8.0) continue;
    double best = 1e9;
    for (const auto& o : rig.out.objects) best = std::min(best, std::hypot(o.state[0] - x, o.state[1] - 1.8));
    worst = std::max(worst, best);
  }
  return worst;
}
}  // namespace

TEST_CASE("Tracker: a truck passing under the pole is held by its real rear when both ends of its visible part are cut",
          "[track][motion]") {
  const double held = truck_under_the_pole(1.0);
  INFO("worst centre error " << held << " m");
  CHECK(held < 0.5);
  // Control: with no end taken as real the box is measured as the visible
  // part, more than a metre ahead of the truck's centre.
  CHECK(truck_under_the_pole(0.0) > 1.0);
}

namespace {
// A car drives into view across the 30 m range limit (6 m/s toward the pole,
// 4.5 m to the side); only the points the sensor sees are kept. Returns how
// many of the frames in which its rear is still out of range publish it as a
// car (counted from its fifth frame).
int car_into_range(bool cut_length_lower_bound, int& frames) {
  rt::TrackingConfig tc;
  tc.cut_length_lower_bound = cut_length_lower_bound;
  PoleRig rig(tc, 52);
  int as_car = 0;
  frames = 0;
  for (int k = 0; k < 20; ++k) {
    const std::size_t hidden = rig.step({33.5 - 0.6 * k, 4.5, kPi, 4.6, 1.85, 1.5}, k);
    if (hidden == 0 || k < 5 || rig.out.objects.size() != 1) continue;
    ++frames;
    as_car += rig.out.objects[0].object_class == rt::ObjectClass::kCar ? 1 : 0;
  }
  return as_car;
}
}  // namespace

TEST_CASE("Tracker: a car coming into range is a car while its rear is still out of range", "[track][class]") {
  int frames = 0;
  const int held = car_into_range(true, frames);
  INFO(held << " of " << frames << " frames published as a car");
  REQUIRE(frames >= 3);
  CHECK(held == frames);
  // Control: the visible part's length taken as the length, the car is
  // something smaller in some of those frames.
  int frames_control = 0;
  const int control = car_into_range(false, frames_control);
  INFO("control: " << control << " of " << frames_control);
  CHECK(control < frames_control);
}

namespace {
// A car drives out of range (8 m/s away from the pole, 4.5 m to the side);
// only the points the sensor sees are kept. Returns how many frames its track
// is still published after the last frame in which any of it is seen.
int frames_after_leaving(bool delete_out_of_view) {
  rt::TrackingConfig tc;
  tc.delete_out_of_view = delete_out_of_view;
  PoleRig rig(tc, 53);
  int last_seen = -1, published_after = 0;
  for (int k = 0; k < 40; ++k) {
    const rt::test::SceneBox car{20.0 + 0.8 * k, 4.5, 0.0, 4.6, 1.85, 1.5};
    rig.step(car, k);
    if (!rig.pc.empty()) {
      last_seen = k;
      REQUIRE(rig.out.objects.size() == 1);  // tracked while any of it is seen
    } else if (last_seen >= 0 && !rig.out.objects.empty()) {
      ++published_after;
    }
  }
  REQUIRE(last_seen >= 5);
  return published_after;
}
}  // namespace

TEST_CASE("Tracker: a track whose box has left the view is deleted at once", "[track][motion][management]") {
  // Nothing of it can be seen or update it out there: no phantom box.
  CHECK(frames_after_leaving(true) == 0);
  // Control: coasting for t_delete_visible (1 s) in the "visible" default map.
  const int coasted = frames_after_leaving(false);
  INFO("control: published " << coasted << " frames after it left");
  CHECK(coasted >= 5);
}

namespace {
// A 10 m truck drives into view across the 30 m range limit (7 m/s toward
// the pole, 1.8 m to the side); only the points the sensor sees are kept.
// Returns the mean shortfall of the published length behind the visible
// part's length over the frames in which its rear is still out of range.
double truck_into_range(bool lower_bound_growth) {
  rt::TrackingConfig tc;
  tc.dim_lower_bound_growth = lower_bound_growth;
  tc.cut_length_from_class = false;  // the grid's growth alone (the class prior's completion: below)
  PoleRig rig(tc, 54);
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 30; ++k) {
    const std::size_t hidden = rig.step({36.0 - 0.7 * k, 1.8, kPi, 10.0, 2.5, 3.6}, k);
    if (hidden == 0 || k < 12 || rig.out.objects.size() != 1) continue;  // from 1.2 s on: ~7 m of it in view
    float x0 = 1e9F, x1 = -1e9F;
    for (std::size_t i = 0; i < rig.pc.size(); ++i) {
      x0 = std::min(x0, rig.pc.x[i]);
      x1 = std::max(x1, rig.pc.x[i]);
    }
    sum += static_cast<double>(x1 - x0) - rig.out.objects[0].dims[0];
    ++n;
  }
  REQUIRE(n >= 5);
  return sum / n;
}
}  // namespace

TEST_CASE("Tracker: a truck coming into range grows with its visible part", "[track][motion][dim]") {
  const double lag = truck_into_range(true);
  INFO("mean shortfall behind the visible length: " << lag << " m");
  CHECK(lag < 0.6);
  // Control: the plain grid update lags ~8 frames behind the growth.
  const double control = truck_into_range(false);
  INFO("control: " << control << " m");
  CHECK(control > 2.0);
}

namespace {
// A 10 m truck drives into range toward the pole (7 m/s along -x, its rear
// beyond the 30 m range limit). Returns the mean centre error [m] over the
// frames while less than 6 m of it is in range, its velocity trusted,
// and counts the measurement model's class_length cases in `cases`.
double truck_entering_centre_error(bool from_class, std::uint64_t& cases, double& worst_speed_error) {
  rt::TrackingConfig tc;
  tc.cut_length_from_class = from_class;
  PoleRig rig(tc, 57);
  double sum = 0.0;
  int n = 0;
  cases = 0;
  worst_speed_error = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double x = 34.0 - 0.7 * k;
    rig.step({x, 1.8, kPi, 10.0, 2.5, 3.6}, k);
    cases += rig.st.cases[static_cast<std::size_t>(rt::MeasurementCase::kClassLength)];
    // From 0.5 s after the velocity is trusted, on through the frames in
    // which the truck comes wholly into range and the completion ends.
    if (k >= tc.heading_align_frames + 5 && rig.out.objects.size() == 1)
      worst_speed_error =
          std::max(worst_speed_error, std::abs(std::hypot(rig.out.objects[0].state[2], rig.out.objects[0].state[3]) - 7.0));
    const double in_range = 30.0 - (x - 5.0);
    // From the frame the velocity is trusted on (before, the fit's long side, the truck's width, is its axis).
    if (k < tc.heading_align_frames || in_range >= 6.0 || rig.pc.size() < 20 || rig.out.objects.size() != 1) continue;
    sum += std::hypot(rig.out.objects[0].state[0] - x, rig.out.objects[0].state[1] - 1.8);
    ++n;
  }
  REQUIRE(n >= 3);
  return sum / n;
}
}  // namespace

TEST_CASE("Tracker: a truck coming into range is its seen front plus the class prior's length behind it",
          "[track][motion][dim]") {
  std::uint64_t cases = 0, control_cases = 0;
  double speed_error = 0.0, control_speed_error = 0.0;
  const double err = truck_entering_centre_error(true, cases, speed_error);
  INFO("mean centre error while less than 6 m of it is in range: " << err << " m; class_length cases " << cases
                                                                   << "; worst speed error " << speed_error << " m/s");
  CHECK(err < 1.5);
  CHECK(cases >= 3);
  // The prior's length changes, and its end when the truck is wholly in
  // range, move the box at its hidden end: the speed does not jump.
  CHECK(speed_error < 1.5);  // 2.7 m/s when the end of the completion moves the centre
  // Control: the part seen stands for the truck; its centre is metres short.
  const double control = truck_entering_centre_error(false, control_cases, control_speed_error);
  INFO("control: " << control << " m");
  CHECK(control > 2.5);
  CHECK(control_cases == 0);
}

namespace {
// A car drives away along the line of sight (its side seen end-on), and in
// one frame a 3 m longer cluster (a neighbour's roof line merged in) is
// measured. Returns the longest length published from that frame on.
double length_after_merge(double jump) {
  rt::TrackingConfig tc;
  tc.dim_lower_bound_jump = jump;
  rt::test::TrackerRig rig(55, tc);
  auto& [tracker, rng, pc, out, st] = rig;
  double longest = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double x = 10.0 + 0.8 * k;  // 8 m/s, 4 m to the side: within 15 deg of the line of sight
    pc.clear();
    if (k == 25) {
      rt::test::add_box(pc, {x + 1.5, 4.0, 0.0, 7.5, 1.8, 1.5}, rng);
    } else {
      rt::test::add_box(pc, {x, 4.0, 0.0, 4.5, 1.8, 1.5}, rng);
    }
    tracker.step(pc, 6'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    if (k >= 25) longest = std::max(longest, static_cast<double>(out.objects[0].dims[0]));
  }
  return longest;
}
}  // namespace

TEST_CASE("Tracker: a settled length does not jump to a neighbour merged in for a frame", "[track][motion][dim]") {
  const double held = length_after_merge(2.0);
  INFO("longest length after the merge: " << held << " m");
  CHECK(held < 5.0);
  // Control: without the jump limit the lower bound takes the 7.5 m box at
  // once (and the car is published 2 m too long for three frames).
  const double control = length_after_merge(20.0);
  INFO("control: " << control << " m");
  CHECK(control > 6.0);
}

namespace {
// A car drives along y = 5 at 6 m/s; from its 20th frame an object passing
// in front (a truck overtaking it in the nearer lane) hides its rear, the
// end nearest the sensor, 0.3 m more each frame up to 3 m. Returns the worst
// error of the centre along its way while it is partly hidden.
double car_hidden_from_behind(double end_by_prediction_speed) {
  rt::TrackingConfig tc;
  tc.end_by_prediction_speed = end_by_prediction_speed;
  rt::test::TrackerRig rig(56, tc);
  auto& [tracker, rng, pc, out, st] = rig;
  double worst = 0.0;
  PointCloud all;
  for (int k = 0; k < 32; ++k) {
    const double x = 2.0 + 0.6 * k;
    const double hidden = std::clamp(0.3 * (k - 19), 0.0, 3.0);
    pc.clear();
    add_box_seen(pc, all, {x, 5.0, 0.0, 4.5, 1.8, 1.5}, rng, [&](float px, float, float) { return px >= x - 2.25 + hidden; });
    tracker.step(pc, 7'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    if (hidden > 0.0) worst = std::max(worst, std::abs(out.objects[0].state[0] - x));
  }
  return worst;
}
}  // namespace

TEST_CASE("Tracker: a car whose near end is hidden by an object passing in front keeps its centre", "[track][motion]") {
  const double held = car_hidden_from_behind(rt::TrackingConfig{}.end_by_prediction_speed);
  INFO("worst error along its way " << held << " m");
  CHECK(held < 0.3);
  // Control: the edge nearest the sensor kept, the box runs ahead with the
  // occluder's edge.
  const double control = car_hidden_from_behind(0.0);
  INFO("control: " << control << " m");
  CHECK(control > 1.0);
}

namespace {
// A car drives along y = 5 at 7 m/s; in one frame the car ahead, right
// behind which it drives, is one cluster with it (an 8.1 m box reaching
// 3.6 m ahead). Returns the worst error of the published centre along its
// way in that frame and the three after it.
double centre_after_merge(bool merged_box_by_prediction) {
  rt::TrackingConfig tc;
  tc.merged_box_by_prediction = merged_box_by_prediction;
  rt::test::TrackerRig rig(57, tc);
  auto& [tracker, rng, pc, out, st] = rig;
  double worst = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double x = 2.0 + 0.7 * k;
    pc.clear();
    if (k == 25) {
      rt::test::add_box(pc, {x + 1.8, 5.0, 0.0, 8.1, 1.8, 1.5}, rng);
    } else {
      rt::test::add_box(pc, {x, 5.0, 0.0, 4.5, 1.8, 1.5}, rng);
    }
    tracker.step(pc, 8'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    if (k >= 25) worst = std::max(worst, std::abs(out.objects[0].state[0] - x));
  }
  return worst;
}
}  // namespace

TEST_CASE("Tracker: a box with the car ahead merged in is measured by the end the prediction agrees with", "[track][motion]") {
  const double held = centre_after_merge(true);
  INFO("worst error along its way " << held << " m");
  CHECK(held < 0.3);
  // Control: the centre of both cars is fed to the filter.
  const double control = centre_after_merge(false);
  INFO("control: " << control << " m");
  CHECK(control > 0.5);
}

namespace {
// A car waits at (12, 5) for 3 s; then for 10 frames a person stands 0.1 m
// in front of it, one cluster with it. The detector's carving is off
// (detection.carve_margin 0), so the tracker gets the 5.2 m box. Returns
// the worst error of the published centre along the car while the person
// is there.
double standing_centre_with_person(double standing_growth_margin) {
  rt::TrackingConfig tc;
  tc.standing_growth_margin = standing_growth_margin;
  rt::DetectionConfig dc;
  dc.carve_margin = 0.0;
  rt::test::TrackerRig rig(58, tc, dc);
  auto& [tracker, rng, pc, out, st] = rig;
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    pc.clear();
    rt::test::add_box(pc, {12.0, 5.0, 0.0, 4.5, 1.8, 1.5}, rng);
    if (k >= 30) rt::test::add_box(pc, {14.65, 5.0, 0.0, 0.6, 0.6, 1.7}, rng);
    tracker.step(pc, 9'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(!out.objects.empty());
    if (k >= 30) worst = std::max(worst, std::abs(out.objects[0].state[0] - 12.0));
  }
  return worst;
}
}  // namespace

TEST_CASE("Tracker: a standing car does not grow toward a person in front of it", "[track][motion]") {
  const double held = standing_centre_with_person(rt::TrackingConfig{}.standing_growth_margin);
  INFO("worst error along the car " << held << " m");
  CHECK(held < 0.1);
  // Control: the centre of car and person together is fed to the filter.
  const double control = standing_centre_with_person(0.0);
  INFO("control: " << control << " m");
  CHECK(control > 0.25);
}

namespace {
// A car drives toward the pole (5 m/s along -x, 3 m to the side). Its first
// five boxes are 3.4 m wide (the fit of a car entering at the edge of the
// view, diagonal), then 1.9 m; near the pole its near side goes into the
// blind zone, a width cut by the view. Returns the worst error of the
// published centre across the road while the near side is hidden.
double width_cut_under_pole(double cut_width_seen_margin) {
  rt::TrackingConfig tc;
  tc.cut_width_seen_margin = cut_width_seen_margin;
  PoleRig rig(tc, 61);
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    const std::size_t hidden = rig.step({22.0 - 0.5 * k, 3.0, kPi, 4.6, k < 5 ? 3.4 : 1.9, 1.5}, k);
    REQUIRE(rig.out.objects.size() == 1);
    if (k >= 25 && hidden > 0) worst = std::max(worst, std::abs(rig.out.objects[0].state[1] - 3.0));
  }
  return worst;
}
}  // namespace

TEST_CASE("Tracker: a width cut by the view is completed with the settled width, not a wide fit seen once", "[track][motion]") {
  const double held = width_cut_under_pole(rt::TrackingConfig{}.cut_width_seen_margin);
  INFO("worst error across the road " << held << " m");
  CHECK(held < 0.45);
  // Control: the 3.4 m seen once completes the cut side.
  const double control = width_cut_under_pole(20.0);
  INFO("control: " << control << " m");
  CHECK(control > 0.8);
}
