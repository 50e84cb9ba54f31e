// Fragments of one object: births on boxes overlapping a track are
// suppressed, and a cluster inside a track's box is that track's.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "track/observer_scene.hpp"
#include "tracker_rig.hpp"

namespace {
constexpr std::int64_t kT0 = 1'700'000'000'000'000'000;
constexpr std::int64_t kFrameNs = 100'000'000;  // 10 Hz

// A stationary car outline 4 x 1.9 m centred at (cx, 0): its two long sides and
// the near end, 0.1 m apart (one cluster), and a blob inside it 0.95 m from
// every side (a second cluster beyond the 0.5 m tolerance): the cabin seen
// through the windows.
void car_with_inner_blob(rt::PointCloud& pc, double cx, bool blob) {
  for (double z = 0.4; z <= 1.41; z += 0.2) {
    for (double x = -2.0; x <= 2.01; x += 0.1) {
      pc.push_back(static_cast<float>(cx + x), -0.95F, static_cast<float>(z));
      pc.push_back(static_cast<float>(cx + x), 0.95F, static_cast<float>(z));
    }
    for (double y = -0.85; y <= 0.86; y += 0.1)
      pc.push_back(static_cast<float>(cx - 2.0), static_cast<float>(y), static_cast<float>(z));
  }
  if (!blob) return;
  for (double z = 0.8; z <= 1.41; z += 0.2) {
    for (double x = -0.1; x <= 0.11; x += 0.1) {
      for (double y = -0.1; y <= 0.11; y += 0.1)
        pc.push_back(static_cast<float>(cx + x), static_cast<float>(y), static_cast<float>(z));
    }
  }
}
}  // namespace

TEST_CASE("Tracker: a cluster inside an object's box starts no second track", "[track][tracker][fragments]") {
  for (const bool blob_from_start : {true, false}) {
    INFO("blob from the first frame: " << blob_from_start);
    rt::test::TrackerRig rig(3);
    std::set<std::uint32_t> ids;
    for (int k = 0; k < 30; ++k) {
      rig.pc.clear();
      car_with_inner_blob(rig.pc, 12.0, blob_from_start || k >= 10);
      rig.tracker.step(rig.pc, kT0 + k * kFrameNs, rig.out, rig.st);
      INFO("frame " << k);
      if (k == 0 && blob_from_start) {
        // Two unassociated boxes, the blob's inside the outline's: one birth.
        CHECK(rig.tracker.detections().size() == 2);
        CHECK(rig.st.births == 1);
        CHECK(rig.st.births_suppressed == 1);
      }
      // One object, one identity.
      REQUIRE(rig.out.objects.size() == 1);
      ids.insert(rig.out.objects[0].id);
    }
    CHECK(ids.size() == 1);
  }
}

TEST_CASE("Tracker: publish_min_existence hides young tracks but keeps them", "[track][tracker][existence]") {
  rt::TrackingConfig tc;
  tc.publish_min_existence = 0.6;  // a newborn track has p_e = 0.5
  rt::test::TrackerRig rig(4, tc);
  bool hidden_first = false, shown_later = false;
  std::uint32_t id = 0;
  for (int k = 0; k < 20; ++k) {
    rig.pc.clear();
    car_with_inner_blob(rig.pc, 12.0, false);
    rig.tracker.step(rig.pc, kT0 + k * kFrameNs, rig.out, rig.st);
    CHECK(rig.st.tracks == 1);  // kept internally all along
    if (k == 0) hidden_first = rig.out.objects.empty();
    if (k == 19 && rig.out.objects.size() == 1) {
      shown_later = true;
      id = rig.out.objects[0].id;
    }
  }
  CHECK(hidden_first);
  CHECK(shown_later);
  CHECK(id == 1);  // the hidden track itself, not a new one
}

TEST_CASE("Tracker: a track is published from its second association, a cluster seen once never", "[track][tracker][existence]") {
  // The default (tracking.publish_min_associations 2), not the tests' from_birth.
  auto run = [](const rt::TrackingConfig& tc, std::vector<std::size_t>& published, std::vector<std::uint32_t>& ids) {
    rt::Tracker tracker({}, tc, 20000);
    rt::PointCloud pc;
    rt::ObjectList out;
    rt::TrackerStats st;
    std::mt19937 rng(6);
    for (int k = 0; k < 6; ++k) {
      pc.clear();
      car_with_inner_blob(pc, 12.0, false);
      if (k == 2) rt::test::add_person(pc, 6.0, 5.0, rng);  // one frame only
      tracker.step(pc, kT0 + k * kFrameNs, out, st);
      published.push_back(out.objects.size());
      for (const auto& o : out.objects) ids.push_back(o.id);
    }
  };
  std::vector<std::size_t> published;
  std::vector<std::uint32_t> ids;
  run(rt::TrackingConfig{}, published, ids);
  CHECK(published == std::vector<std::size_t>{0, 1, 1, 1, 1, 1});                        // the person seen once: never
  CHECK(std::set<std::uint32_t>(ids.begin(), ids.end()) == std::set<std::uint32_t>{1});  // the car's own track
  SECTION("control: publish_min_associations 1 publishes both from their birth") {
    rt::TrackingConfig tc;
    tc.publish_min_associations = 1;
    published.clear();
    ids.clear();
    run(tc, published, ids);
    // The person from its birth frame on, coasting (t_delete_visible 1 s).
    CHECK(published == std::vector<std::size_t>{1, 1, 2, 2, 2, 2});
  }
}

namespace {
// n frames of standing boxes; the published objects of the last frame.
rt::ObjectList standing_boxes(const std::vector<rt::test::SceneBox>& boxes, int n, unsigned seed) {
  rt::test::TrackerRig rig(seed);
  for (int k = 0; k < n; ++k) {
    rig.pc.clear();
    for (const auto& b : boxes) rt::test::add_box(rig.pc, b, rig.rng);
    rig.tracker.step(rig.pc, kT0 + k * kFrameNs, rig.out, rig.st);
  }
  return rig.out;
}
}  // namespace

TEST_CASE("Tracker: the two parts of a parked car become one track, two parked cars in line stay two",
          "[track][tracker][fragments]") {
  // Seen from a pole, a parked car is often two clusters: its roof rows a beam
  // spacing apart, its side hidden by the car next to it. Here a 2.2 m rear
  // part and a 1.8 m front part, 0.6 m apart along the car's axis.
  const auto one = standing_boxes({{16.9, 1.5, 0.0, 2.2, 1.8, 1.5}, {19.5, 1.5, 0.0, 1.8, 1.8, 1.5}}, 40, 21);
  REQUIRE(one.objects.size() == 1);
  CHECK(one.objects[0].dims[0] > 3.8);  // the car's 4.6 m, not a part
  // Two 4.5 m cars nose to tail 1 m apart: 10 m together, two vehicles.
  const auto two = standing_boxes({{14.0, 1.5, 0.0, 4.5, 1.8, 1.5}, {19.5, 1.5, 0.0, 4.5, 1.8, 1.5}}, 40, 22);
  CHECK(two.objects.size() == 2);
}

namespace {
struct PassBy {
  double max_truck_length = 0.0;  // [m] the parked truck's published length, at most (once settled)
  int ped_frames_missed = 0;      // frames after the first 5 with no track within 0.5 m of the walker
  std::set<std::uint32_t> ped_ids;
};

// A pedestrian walks past the rear of a parked 6.5 m truck, 0.35 m from it:
// closer than the clustering tolerance, so for 2 s the two are one cluster.
PassBy walk_past_parked_truck(double carve_margin, int share_min_points) {
  rt::DetectionConfig dc;
  dc.carve_margin = carve_margin;
  dc.share_min_points = share_min_points;
  rt::test::TrackerRig rig(31, {}, dc);
  const rt::test::SceneBox truck{18.5, 5.0, 0.0, 6.5, 2.2, 2.8};
  PassBy r;
  for (int k = 0; k < 90; ++k) {
    const double py = 12.0 - 0.12 * k;  // 1.2 m/s along -y, passing the truck's rear (y 3.9 to 6.1) at frames 49-67
    rig.pc.clear();
    rt::test::add_box(rig.pc, truck, rig.rng);
    rt::test::add_person(rig.pc, 14.75, py, rig.rng);
    rig.tracker.step(rig.pc, kT0 + k * kFrameNs, rig.out, rig.st);
    bool ped_seen = false;
    for (const auto& o : rig.out.objects) {
      if (k >= 10 && std::hypot(o.state[0] - 18.5, o.state[1] - 5.0) < 1.5)
        r.max_truck_length = std::max(r.max_truck_length, o.dims[0]);
      if (std::hypot(o.state[0] - 14.75, o.state[1] - py) < 0.5) {
        ped_seen = true;
        if (k >= 5) r.ped_ids.insert(o.id);
      }
    }
    if (k >= 5 && !ped_seen) ++r.ped_frames_missed;
  }
  return r;
}
}  // namespace

TEST_CASE("Tracker: a pedestrian passing a parked truck closer than the clustering tolerance keeps its track",
          "[track][tracker][fragments]") {
  // The truck stands and its size is settled: the walker's points beyond its
  // box are carved off its detection and update the walker's own track.
  const int share = rt::DetectionConfig{}.share_min_points;
  const PassBy carved = walk_past_parked_truck(0.25, share);
  CHECK(carved.max_truck_length < 7.0);
  CHECK(carved.ped_frames_missed == 0);
  CHECK(carved.ped_ids.size() == 1);
  // Without carving, sharing between the two boxes (detection.share_min_points)
  // keeps the walker too.
  const PassBy shared = walk_past_parked_truck(0.0, share);
  CHECK(shared.ped_frames_missed == 0);
  CHECK(shared.ped_ids.size() == 1);
  // Without either the truck swallows the walker: the control shows the
  // scene is the hard case. Its length is held even so: a standing track
  // does not grow by more than tracking.standing_growth_margin.
  const PassBy merged = walk_past_parked_truck(0.0, 0);
  CHECK(merged.ped_frames_missed > 5);
  CHECK(merged.max_truck_length < 7.0);
}

namespace {
struct DriveBy {
  std::set<std::uint32_t> parked_ids, mover_ids;  // ids published near each car (from frame 10 on)
  double max_parked_length = 0.0;                 // [m]
  int parked_frames_missed = 0;
};

// A car drives past a parked car, side by side 0.35 m apart (closer than the
// clustering tolerance: one cluster while they overlap along the road).
DriveBy drive_past_parked_car(double carve_margin, int share_min_points) {
  rt::DetectionConfig dc;
  dc.carve_margin = carve_margin;
  dc.share_min_points = share_min_points;
  rt::test::TrackerRig rig(41, {}, dc);
  const rt::test::SceneBox parked{18.0, -4.0, 0.0, 4.5, 1.8, 1.5};
  DriveBy r;
  for (int k = 0; k < 80; ++k) {
    const double mx = 4.0 + 0.3 * k;  // 3 m/s along +x, beside the parked car at frames 32-68
    rig.pc.clear();
    rt::test::add_box(rig.pc, parked, rig.rng);
    rt::test::add_box(rig.pc, {mx, -1.85, 0.0, 4.5, 1.8, 1.5}, rig.rng);
    rig.tracker.step(rig.pc, kT0 + k * kFrameNs, rig.out, rig.st);
    if (k < 10) continue;
    bool parked_seen = false;
    for (const auto& o : rig.out.objects) {
      if (std::hypot(o.state[0] - 18.0, o.state[1] + 4.0) < 1.0) {
        parked_seen = true;
        r.parked_ids.insert(o.id);
        r.max_parked_length = std::max(r.max_parked_length, o.dims[0]);
      }
      if (std::hypot(o.state[0] - mx, o.state[1] + 1.85) < 1.0) r.mover_ids.insert(o.id);
    }
    if (!parked_seen) ++r.parked_frames_missed;
  }
  return r;
}
}  // namespace

TEST_CASE("Tracker: a car driving past a parked one closer than the clustering tolerance leaves it as it was",
          "[track][tracker][fragments]") {
  // The parked car holds the points inside its settled box: the mover does
  // not take them, its box does not grow over both, and the parked car is
  // not deleted as its fragment.
  const int share = rt::DetectionConfig{}.share_min_points;
  const DriveBy held = drive_past_parked_car(0.25, share);
  CHECK(held.parked_frames_missed == 0);
  CHECK(held.parked_ids.size() == 1);
  CHECK(held.mover_ids.size() == 1);
  CHECK(held.max_parked_length < 5.0);
  // Without holding and carving, sharing between the two boxes
  // (detection.share_min_points) leaves it as it was too.
  const DriveBy shared = drive_past_parked_car(0.0, share);
  CHECK(shared.parked_frames_missed == 0);
  CHECK(shared.parked_ids.size() == 1);
  CHECK(shared.mover_ids.size() == 1);
  const DriveBy merged = drive_past_parked_car(0.0, 0);  // control: without holding, carving and sharing
  CHECK(merged.parked_frames_missed > 10);               // the mover took it
}
