// Re-identification of deleted tracks (tracking.reid_*) and the coasting
// prediction (tracking.coast_constant_velocity).
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>

#include "track/observer_scene.hpp"
#include "tracker_rig.hpp"
#include "track/tracker.hpp"

namespace {
constexpr std::int64_t kFrameNs = 100'000'000;

struct HiddenRun {
  std::uint32_t id_before = 0;     // the car's id in its last frame before it is hidden
  std::uint32_t id_after = 0;      // the id of the track on the box that comes out
  std::uint32_t reidentified = 0;  // stats.reidentified summed over the run
  int published_while_hidden = 0;  // frames in which a track was still published while hidden
};

// A car drives along y = 5 at 6 m/s for 2 s, is hidden for `hidden_frames`
// (a truck passing in front), and then a box `comes_out` (its centre offset
// along the way from where the car really is, its size) is seen for 10 frames.
HiddenRun hidden_and_back(const rt::TrackingConfig& tc, int hidden_frames, double offset = 0.0, double out_l = 4.5,
                          double out_w = 1.8) {
  rt::test::TrackerRig rig(71, tc);
  auto& [tracker, rng, pc, out, st] = rig;
  HiddenRun r;
  const int seen = 20;
  for (int k = 0; k < seen + hidden_frames + 10; ++k) {
    const double x = 2.0 + 0.6 * k;
    pc.clear();
    const bool hidden = k >= seen && k < seen + hidden_frames;
    if (!hidden) {
      const bool back = k >= seen + hidden_frames;
      rt::test::add_box(pc, {back ? x + offset : x, 5.0, 0.0, back ? out_l : 4.5, back ? out_w : 1.8, 1.5}, rng);
    }
    tracker.step(pc, 3'000'000'000LL + k * kFrameNs, out, st);
    r.reidentified += st.reidentified;
    if (k == seen - 1) {
      REQUIRE(out.objects.size() == 1);
      r.id_before = out.objects[0].id;
    }
    if (hidden && !out.objects.empty()) ++r.published_while_hidden;
    if (k == seen + hidden_frames + 9) {
      REQUIRE(out.objects.size() == 1);
      r.id_after = out.objects[0].id;
    }
  }
  return r;
}
}  // namespace

TEST_CASE("Tracker: a car hidden longer than t_delete comes out under the id it went in with", "[track][management][reid]") {
  const rt::TrackingConfig tc;
  // 2.4 s hidden (the truck scene's car): deleted after t_delete_visible (1 s).
  const HiddenRun r = hidden_and_back(tc, 24);
  INFO("id before " << r.id_before << ", after " << r.id_after);
  CHECK(r.id_after == r.id_before);
  CHECK(r.reidentified == 1);
  // The deletion itself is the paper's: nothing is published once t_delete has passed.
  CHECK(r.published_while_hidden <= 11);
  // Control: without re-identification the car is born anew.
  rt::TrackingConfig off = tc;
  off.reid_max_gap = 0.0;
  const HiddenRun c = hidden_and_back(off, 24);
  INFO("control: id before " << c.id_before << ", after " << c.id_after);
  CHECK(c.id_after != c.id_before);
  CHECK(c.reidentified == 0);
  CHECK(c.published_while_hidden == r.published_while_hidden);
}

TEST_CASE("Tracker: a box that does not fit the lost track starts a track of its own", "[track][management][reid]") {
  const rt::TrackingConfig tc;
  SECTION("hidden longer than reid_max_gap") {
    const HiddenRun r = hidden_and_back(tc, 45);  // 4.5 s > 4 s
    CHECK(r.id_after != r.id_before);
    CHECK(r.reidentified == 0);
  }
  SECTION("far from the place predicted") {
    // 2.4 s at 6 m/s: the margin along the way is 1 + (0.5 + 0.15 * 6) * 2.4 = 4.4 m beyond the half length.
    const HiddenRun r = hidden_and_back(tc, 24, 8.0);
    CHECK(r.id_after != r.id_before);
    CHECK(r.reidentified == 0);
    const HiddenRun near = hidden_and_back(tc, 24, 5.0);  // within 2.25 + 4.4 m
    CHECK(near.id_after == near.id_before);
  }
  SECTION("larger than the lost track") {
    const HiddenRun r = hidden_and_back(tc, 24, 0.0, 10.0, 2.5);  // a truck where the car was predicted
    CHECK(r.id_after != r.id_before);
    CHECK(r.reidentified == 0);
  }
}

namespace {
// A car accelerates at 2 m/s^2 along y = 5 for 2.5 s, then is hidden.
// Returns the published speed 0.9 s into the hiding less that of its first
// frame unseen (predicted from a frame with an association: the input
// applies to that one).
double speed_gain_while_coasting(bool constant_velocity) {
  rt::TrackingConfig tc;
  tc.coast_constant_velocity = constant_velocity;
  rt::test::TrackerRig rig(72, tc);
  auto& [tracker, rng, pc, out, st] = rig;
  double last_seen = 0.0;
  for (int k = 0; k < 35; ++k) {
    const double t = 0.1 * k;
    pc.clear();
    if (k < 25) rt::test::add_box(pc, {2.0 + 3.0 * t + t * t, 5.0, 0.0, 4.5, 1.8, 1.5}, rng);
    tracker.step(pc, 5'000'000'000LL + k * kFrameNs, out, st);
    REQUIRE(out.objects.size() == 1);
    const double speed = std::hypot(out.objects[0].state[2], out.objects[0].state[3]);
    if (k == 25) last_seen = speed;
    if (k == 33) return speed - last_seen;
  }
  return 0.0;
}
}  // namespace

TEST_CASE("Tracker: a coasting track keeps its last velocity", "[track][motion][kalman]") {
  const double gain = speed_gain_while_coasting(true);
  INFO("speed gained in 0.8 s unseen: " << gain << " m/s");
  CHECK(std::abs(gain) < 0.01);
  // Control: the acceleration input, estimated from a history that is now
  // made of predictions, goes on feeding itself.
  const double control = speed_gain_while_coasting(false);
  INFO("control: " << control << " m/s");
  CHECK(control > 0.1);
}
