#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "detect/detector.hpp"
#include "detect/euclidean_clusterer.hpp"
#include "track/observer_scene.hpp"

using rt::PointCloud;

namespace {
// Brute-force connected components under distance <= tol: the reference semantics.
std::vector<int> brute_labels(const PointCloud& pc, double tol) {
  const std::size_t n = pc.size();
  std::vector<int> label(n, -1);
  int next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (label[s] >= 0) continue;
    std::vector<std::size_t> stack{s};
    label[s] = next;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      for (std::size_t j = 0; j < n; ++j) {
        if (label[j] >= 0) continue;
        const double dx = pc.x[i] - pc.x[j], dy = pc.y[i] - pc.y[j], dz = pc.z[i] - pc.z[j];
        if (dx * dx + dy * dy + dz * dz <= tol * tol) {
          label[j] = next;
          stack.push_back(j);
        }
      }
    }
    ++next;
  }
  return label;
}
}  // namespace

TEST_CASE("Grid clustering has exact Euclidean-distance semantics (random clouds)", "[detect][cluster]") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-4.0F, 4.0F);
    PointCloud pc;
    for (int i = 0; i < 600; ++i) pc.push_back(u(rng), u(rng), u(rng) * 0.3F);
    const double tol = 0.35;
    rt::EuclideanClusterer cl;
    cl.reserve(1000);
    cl.cluster(pc, tol, 1);
    const auto ref = brute_labels(pc, tol);
    // Same partition: every cluster maps to exactly one reference label and sizes match.
    std::vector<int> mine(pc.size(), -1);
    for (std::size_t c = 0; c < cl.clusters().size(); ++c) {
      for (std::uint32_t k = cl.clusters()[c].begin; k < cl.clusters()[c].end; ++k) mine[cl.indices()[k]] = static_cast<int>(c);
    }
    const int nref = *std::max_element(ref.begin(), ref.end()) + 1;
    REQUIRE(static_cast<int>(cl.clusters().size()) == nref);
    std::vector<int> map(static_cast<std::size_t>(nref), -1);
    for (std::size_t i = 0; i < pc.size(); ++i) {
      REQUIRE(mine[i] >= 0);
      auto& m = map[static_cast<std::size_t>(ref[i])];
      if (m < 0) m = mine[i];
      REQUIRE(m == mine[i]);
    }
  }
}

TEST_CASE("Clustering drops clusters below min size, two boxes 0.5 m apart stay apart", "[detect][cluster]") {
  std::mt19937 rng(3);
  PointCloud pc;
  rt::test::add_box(pc, {10.0, 0.0, 0.0, 4.5, 1.8, 1.5}, rng);
  rt::test::add_box(pc, {10.0, 2.3, 0.0, 4.5, 1.8, 1.5}, rng);  // 0.5 m gap
  pc.push_back(20.0F, 5.0F, 1.0F);                              // a lone point
  rt::EuclideanClusterer cl;
  cl.reserve(pc.size());
  cl.cluster(pc, 0.35, 5);
  CHECK(cl.clusters().size() == 2);
  cl.cluster(pc, 0.6, 5);  // the gap is bridged above 0.5 m
  CHECK(cl.clusters().size() == 1);
  cl.cluster(pc, 0.35, 1);
  CHECK(cl.clusters().size() == 3);
}

TEST_CASE("A huge cluster (bus beside the pole) is kept whole and fitted on a subsample", "[detect][cluster]") {
  std::mt19937 rng(5);
  PointCloud pc;
  // A 12 m bus 4 m from the pole, densely sampled: ~8000 points.
  rt::test::add_box(pc, {3.0, 4.0 + 1.25, 0.0, 12.0, 2.5, 3.2}, rng, 0.03);
  REQUIRE(pc.size() > 2000);
  rt::DetectionConfig cfg;
  cfg.max_cluster_points = 2000;
  cfg.fit_max_points = 300;
  rt::Detector det(cfg, pc.size(), 64);
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, {}, out, st);
  REQUIRE(out.size() == 1);
  CHECK(st.huge_clusters == 1);
  CHECK(out[0].huge);
  CHECK(out[0].num_points == pc.size());
  // The subsampled search still finds the bus, the extents come from every point.
  CHECK(out[0].box.l == Approx(12.0).margin(0.15));
  CHECK(std::abs(std::sin(out[0].box.yaw)) < 0.03);
  SECTION("drop_huge_clusters drops it instead") {
    cfg.drop_huge_clusters = true;
    det.reconfigure(cfg);
    det.detect(pc, {}, out, st);
    CHECK(out.empty());
    CHECK(st.dropped_huge == 1);
  }
}

TEST_CASE("Clusters inside a predicted box are merged and associated with it", "[detect][merge]") {
  std::mt19937 rng(9);
  PointCloud pc;
  // A truck seen in two pieces (a gap of 0.8 m in its side) and a pedestrian beside it.
  rt::test::add_box(pc, {12.0, 3.0, 0.0, 4.0, 2.5, 3.0}, rng);
  rt::test::add_box(pc, {16.8, 3.0, 0.0, 4.0, 2.5, 3.0}, rng);
  rt::test::add_person(pc, 14.5, -1.0, rng);
  rt::DetectionConfig cfg;
  rt::Detector det(cfg, pc.size(), 64);
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, {}, out, st);
  CHECK(out.size() == 3);  // no prediction: three separate clusters
  std::vector<rt::TrackHint> hints(1);
  hints[0].box = {14.4, 3.0, 0.0, 8.8, 2.5};
  det.detect(pc, hints, out, st);
  REQUIRE(out.size() == 2);
  CHECK(st.merged == 1);
  const auto& merged = out[0].track == 0 ? out[0] : out[1];
  CHECK(merged.track == 0);
  CHECK(merged.num_clusters == 2);
  CHECK(merged.box.l == Approx(8.8).margin(0.15));
  const auto& person = out[0].track == 0 ? out[1] : out[0];
  CHECK(person.track == -1);
  CHECK(person.cylinder);
}

TEST_CASE("Non-finite points never join a cluster and never make a box", "[detect][cluster]") {
  std::mt19937 rng(12);
  PointCloud pc;
  rt::test::add_box(pc, {10.0, 0.0, 0.0, 4.5, 1.8, 1.5}, rng);
  const std::size_t n = pc.size();
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  pc.push_back(nan, 0.0F, 1.0F);
  pc.push_back(10.0F, inf, 1.0F);
  pc.push_back(1e30F, 1e30F, 1e30F);
  rt::DetectionConfig cfg;
  cfg.min_cluster_points = 1;
  rt::Detector det(cfg, pc.size(), 16);
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, {}, out, st);
  REQUIRE(out.size() == 2);  // the car, and the far (finite) point on its own
  std::size_t car = out[0].num_points == n ? 0 : 1;
  CHECK(out[car].num_points == n);
  for (const auto& d : out) {
    CHECK(std::isfinite(d.box.x));
    CHECK(std::isfinite(d.box.y));
  }
}

TEST_CASE("Elevated fragments (roof scan lines) join the cluster in front of them", "[detect][fragments]") {
  // A far truck seen from the pole: its front face (ground to 3.5 m) at
  // x = 22, and two roof scan lines at z = 3.5 m, 1.5 m and 3.5 m behind it.
  // Ground-plane clustering at 0.5 m gives three clusters.
  std::mt19937 rng(4);
  PointCloud pc;
  rt::test::add_box(pc, {22.05, 1.75, 0.0, 0.1, 2.5, 3.5}, rng);
  auto roof_line = [&](double x) {
    for (double y = 0.5; y <= 3.0; y += 0.1) pc.push_back(static_cast<float>(x), static_cast<float>(y), 3.5F);
  };
  roof_line(23.6);
  roof_line(25.6);
  // A pedestrian 1.5 m behind the truck's face reaches the ground: never a fragment.
  rt::test::add_person(pc, 23.6, 5.0, rng);
  // A tree crown (z 3 to 4 m) above a pedestrian (1.7 m): it does not reach down to the head.
  rt::test::add_person(pc, 12.0, -4.0, rng);
  for (double x = 12.8; x <= 14.3; x += 0.1) {
    for (double y = -5.0; y <= -3.0; y += 0.1) pc.push_back(static_cast<float>(x), static_cast<float>(y), 3.0F);
  }
  rt::DetectionConfig cfg;
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  const rt::MountingConfig pole;  // the paper's node: 5.9 m up
  auto view = [&](double beam_spacing_deg) { return rt::make_view_limits(pole, 0.5, 30.0, 120.0, -45.0, 45.0, beam_spacing_deg); };
  SECTION("joined") {
    rt::Detector det(cfg, pc.size(), 64, view(0.71));
    det.detect(pc, {}, out, st);
    CHECK(st.clusters == 6);
    REQUIRE(out.size() == 4);  // truck (3 clusters), pedestrian, pedestrian, crown
    const auto truck = std::find_if(out.begin(), out.end(), [](const rt::Detection& d) { return d.num_clusters == 3; });
    REQUIRE(truck != out.end());
    CHECK(std::max(truck->box.l, truck->box.w) == Approx(25.6 - 22.0).margin(0.15));
    for (const auto& d : out) {
      if (&d != &*truck) CHECK(d.num_clusters == 1);
    }
  }
  SECTION("the gap is bounded by the beam spacing at the fragment's height") {
    // 0.1 deg between beams: at 23 m, 2.4 m below the sensor, beams hit the roof
    // 0.39 m apart, so a 1.5 m gap is no gap between two beams.
    rt::Detector det(cfg, pc.size(), 64, view(0.1));
    det.detect(pc, {}, out, st);
    CHECK(out.size() == 6);
  }
  SECTION("off") {
    cfg.fragment_min_z = 0.0;
    rt::Detector det(cfg, pc.size(), 64, view(0.71));
    det.detect(pc, {}, out, st);
    CHECK(out.size() == 6);
  }
}

namespace {
// What the e1r on the 5.9 m pole sees of a car at the 30 m range limit (the
// simulator's points, straight road, 1.8 s): its face at x = 26.05 (four
// beams, 0.4 to 1.4 m), one column down its near side at y = 0.82 (the beams
// hit it at fixed places as they climb), and the last beam in range on its
// roof at x = 27.53. The side column and the roof line are one cluster,
// 0.9 m behind the face; its lowest point is 0.2 m up.
void car_at_the_range_limit(PointCloud& pc, double face_depth = 0.0) {
  for (double y = 1.06; y <= 2.61; y += 0.27) {
    for (const double z : {0.40, 0.74, 1.07, 1.40}) {
      pc.push_back(26.05F, static_cast<float>(y), static_cast<float>(z));
      // A deeper support: the car in front seen along its side.
      for (double d = 0.2; d <= face_depth; d += 0.2) pc.push_back(static_cast<float>(26.05 - d), 1.06F, static_cast<float>(z));
    }
  }
  const float side[5][3] = {
      {26.97F, 0.82F, 0.21F}, {27.13F, 0.83F, 0.52F}, {27.23F, 0.83F, 0.85F}, {27.34F, 0.82F, 1.18F}, {27.51F, 0.83F, 1.50F}};
  for (const auto& p : side) pc.push_back(p[0], p[1], p[2]);
  for (double y = 1.10; y <= 2.51; y += 0.28) pc.push_back(27.53F, static_cast<float>(y), 1.50F);
}
}  // namespace

TEST_CASE("A roof line held down by one column of a grazing side joins the face in front of it", "[detect][fragments]") {
  const rt::MountingConfig pole;
  const auto view = rt::make_view_limits(pole, 0.5, 30.0, 120.0, -45.0, 45.0, 0.71);
  rt::DetectionConfig cfg;
  cfg.min_cluster_points = 3;
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  PointCloud pc;
  car_at_the_range_limit(pc);
  SECTION("joined: one car") {
    rt::Detector det(cfg, pc.size(), 16, view);
    det.detect(pc, {}, out, st);
    CHECK(st.clusters == 2);
    REQUIRE(out.size() == 1);
    CHECK(out[0].num_clusters == 2);
    CHECK(out[0].num_points == pc.size());
  }
  SECTION("off (side_column_width 0): two objects") {
    cfg.side_column_width = 0.0;
    rt::Detector det(cfg, pc.size(), 16, view);
    det.detect(pc, {}, out, st);
    CHECK(out.size() == 2);
  }
  SECTION("a whole vehicle in front, 1.6 m deep, is another vehicle") {
    pc.clear();
    car_at_the_range_limit(pc, 1.6);
    rt::Detector det(cfg, pc.size(), 16, view);
    det.detect(pc, {}, out, st);
    CHECK(out.size() == 2);
  }
  SECTION("a pedestrian behind a face, legs hidden but for one column, keeps apart") {
    pc.clear();
    // The face (a car's rear) at x = 12.6; the pedestrian 0.6 m behind it,
    // within the beam gap at 13 m and beyond the clustering tolerance.
    for (double y = -2.1; y <= -0.89; y += 0.2) {
      for (const double z : {0.2, 0.6, 1.0, 1.4}) pc.push_back(12.6F, static_cast<float>(y), static_cast<float>(z));
    }
    for (const double z : {0.3, 0.6, 0.9}) pc.push_back(13.2F, -1.5F, static_cast<float>(z));
    for (double y = -1.75; y <= -1.24; y += 0.1) {
      for (const double z : {1.1, 1.3, 1.5, 1.7}) pc.push_back(13.2F, static_cast<float>(y), static_cast<float>(z));
    }
    rt::Detector det(cfg, pc.size(), 16, view);
    det.detect(pc, {}, out, st);
    CHECK(out.size() == 2);
    SECTION("control: side_roof_width 0.4 takes shoulders for a roof") {
      cfg.side_roof_width = 0.4;
      det.reconfigure(cfg);
      det.detect(pc, {}, out, st);
      CHECK(out.size() == 1);
    }
  }
}

TEST_CASE("A radial line (one column down a side seen at a grazing angle) is marked, a rear face or a person is not",
          "[detect][fragments]") {
  std::mt19937 rng(8);
  PointCloud pc;
  // One column of the near side of a truck in the next lane (y = 0.5 m):
  // eleven rings hit it 0.1 m apart in x as they climb from 0.4 to 3.4 m.
  for (int k = 0; k <= 10; ++k) pc.push_back(24.5F + 0.1F * static_cast<float>(k), 0.5F, 0.4F + 0.3F * static_cast<float>(k));
  // A car's rear face across the line of sight, at x = 15.
  rt::test::add_box(pc, {15.0, -3.0, 0.0, 0.1, 1.8, 1.4}, rng);
  // A pedestrian.
  rt::test::add_person(pc, 10.0, 4.0, rng);
  rt::DetectionConfig cfg;
  cfg.min_cluster_points = 3;
  rt::Detector det(cfg, pc.size(), 16);
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, {}, out, st);
  REQUIRE(out.size() == 3);
  int radial = 0;
  for (const auto& d : out) {
    if (d.radial_line) {
      ++radial;
      CHECK(d.box.x == Approx(25.0).margin(0.1));
    }
  }
  CHECK(radial == 1);
  SECTION("off") {
    cfg.radial_line_width = 0.0;
    det.reconfigure(cfg);
    det.detect(pc, {}, out, st);
    REQUIRE_FALSE(out.empty());  // the loop below checks something
    for (const auto& d : out) CHECK_FALSE(d.radial_line);
  }
}

TEST_CASE("A fragment beyond the end of a track's reach merges along the track, not across it", "[detect][merge]") {
  std::mt19937 rng(12);
  PointCloud pc;
  // A truck's body, 10.6 m of it seen, heading +x; its track's grid still
  // says 7.6 m, its last measurement 10.6 m.
  rt::test::add_box(pc, {5.5, 1.75, 0.0, 10.6, 2.5, 3.8}, rng);
  // The far end of its roof, a line 0.6 m beyond the body (30 points).
  for (int k = 0; k < 30; ++k) pc.push_back(11.4F, 0.55F + 0.08F * static_cast<float>(k), 3.8F);
  // A cyclist in the next lane, 1 m beside the body.
  rt::test::add_person(pc, 6.0, 4.3, rng, 0.6, 1.75);
  rt::DetectionConfig cfg;
  cfg.fragment_min_z = 0.0;  // joining would take the roof line too: test the merge alone
  rt::Detector det(cfg, pc.size(), 16);
  std::vector<rt::TrackHint> hints(1);
  hints[0].box = {5.3, 1.75, 0.0, 7.6, 2.5};     // the reach ends at 10.6 m,
  hints[0].reach = {5.3, 1.75, 0.0, 10.6, 2.5};  // 11.6 m with the margin
  hints[0].num_points = 2000;
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, hints, out, st);
  REQUIRE(out.size() == 2);
  const auto& truck = out[0].track == 0 ? out[0] : out[1];
  CHECK(truck.track == 0);
  CHECK(truck.num_clusters == 2);  // body and roof line
  CHECK(truck.box.l == Approx(11.4 - 0.2).margin(0.15));
  CHECK((out[0].track == 0 ? out[1] : out[0]).track == -1);  // the cyclist stays apart
  SECTION("without the margin the roof line is a detection of its own") {
    cfg.fragment_merge_margin = 0.0;
    det.reconfigure(cfg);
    det.detect(pc, hints, out, st);
    CHECK(out.size() == 3);
  }
}

TEST_CASE("A whole group in line with a moving track's reach merges, beside it, or for a standing track, it does not",
          "[detect][merge]") {
  std::mt19937 rng(13);
  PointCloud pc;
  // A truck coming toward the sensor: its front face (x = 23.8) left its
  // lagging predicted box (centre 26, 2.4 m long) but touches its reach
  // (the last measurement, 4.6 m long).
  rt::test::add_box(pc, {23.85, 1.75, 0.0, 0.3, 2.5, 3.6}, rng);
  // A parked car beside the track's lane, overlapping the reach's length.
  rt::test::add_box(pc, {26.0, 4.6, 0.0, 4.5, 1.8, 1.5}, rng);
  rt::DetectionConfig cfg;
  rt::Detector det(cfg, pc.size(), 16);
  std::vector<rt::TrackHint> hints(1);
  hints[0].box = {26.0, 1.75, 0.0, 2.4, 2.5};
  hints[0].reach = {26.0, 1.75, 0.0, 4.6, 2.5};
  std::uint32_t face = 0;
  for (std::size_t i = 0; i < pc.size(); ++i) face += pc.x[i] < 24.5F ? 1U : 0U;
  hints[0].num_points = 2 * face;  // the face is half the truck seen so far: no fragment
  hints[0].moving = true;
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, hints, out, st);
  REQUIRE(out.size() == 2);
  int merged = 0;
  for (const auto& d : out) {
    if (d.track == 0) {
      ++merged;
      CHECK(d.box.x == Approx(23.85).margin(0.2));  // the front face
    }
  }
  CHECK(merged == 1);
  SECTION("a standing track takes nothing beyond its box") {
    hints[0].moving = false;
    det.detect(pc, hints, out, st);
    REQUIRE_FALSE(out.empty());  // the loop below checks something
    for (const auto& d : out) CHECK(d.track == -1);
  }
  SECTION("a group with more points than the track had merges up to in_line_max_points_ratio") {
    // Coming closer, the truck gains points every frame: its face now has
    // 1.4 times what the whole track had.
    hints[0].num_points = static_cast<std::uint32_t>(face / 1.4);
    det.detect(pc, hints, out, st);
    int taken = 0;
    for (const auto& d : out) taken += d.track == 0 ? 1 : 0;
    CHECK(taken == 1);
    cfg.in_line_max_points_ratio = 1.0;  // no larger than the track: the face stays apart
    det.reconfigure(cfg);
    det.detect(pc, hints, out, st);
    REQUIRE_FALSE(out.empty());  // the loop below checks something
    for (const auto& d : out) CHECK(d.track == -1);
    cfg.in_line_max_points_ratio = 1.5;
    det.reconfigure(cfg);
    // Ten times the track's points is no part of it (a car a pedestrian walks to).
    hints[0].num_points = face / 10;
    det.detect(pc, hints, out, st);
    REQUIRE_FALSE(out.empty());  // the loop below checks something
    for (const auto& d : out) CHECK(d.track == -1);
  }
}

TEST_CASE("Two people clustered together are shared out between their tracks, one body tracked twice is not", "[detect][share]") {
  std::mt19937 rng(21);
  PointCloud pc;
  // Side by side, walking along +x, 0.7 m apart centre to centre: one cluster
  // at the 0.5 m tolerance.
  rt::test::add_person(pc, 10.0, -6.0, rng);
  rt::test::add_person(pc, 10.0, -6.7, rng);
  rt::DetectionConfig cfg;
  cfg.person_split_tolerance = 0.0;  // sharing alone (the split by shape: test_person_split.cpp)
  rt::Detector det(cfg, pc.size(), 16);
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, {}, out, st);
  REQUIRE(out.size() == 1);  // one cluster without tracks
  std::vector<rt::TrackHint> hints(2);
  for (int k = 0; k < 2; ++k) {
    hints[k].box = {10.05, k == 0 ? -5.95 : -6.75, 0.0, 0.5, 0.5};
    hints[k].cylinder = true;
    hints[k].num_points = 40;
    hints[k].vx = 1.3;
  }
  det.detect(pc, hints, out, st);
  REQUIRE(out.size() == 2);
  CHECK(st.shared == 2);
  for (const auto& d : out) {
    REQUIRE(d.track >= 0);
    CHECK(d.box.y == Approx(d.track == 0 ? -6.0 : -6.7).margin(0.1));
  }
  SECTION("off: the nearest track takes the pair") {
    cfg.split_min_separation = 0.0;
    det.reconfigure(cfg);
    det.detect(pc, hints, out, st);
    REQUIRE(out.size() == 1);
    CHECK(st.shared == 0);
  }
  SECTION("two tracks moving alike one behind the other are one body: no sharing, the usual merging") {
    hints[0].box = {9.7, -6.35, 0.0, 0.5, 0.5};
    hints[1].box = {10.4, -6.35, 0.0, 0.5, 0.5};
    hints[0].vx = hints[1].vx = -4.5;  // a cyclist riding along x, tracked twice
    hints[1].num_points = 60;
    det.detect(pc, hints, out, st);
    REQUIRE(out.size() == 1);
    CHECK(st.shared == 0);
    CHECK(out[0].track >= 0);  // the nearest predicted centre takes the whole group
  }
}

TEST_CASE("A cyclist crossing just in front of a car is shared out between their two boxes", "[detect][share]") {
  std::mt19937 rng(23);
  PointCloud pc;
  // A car heading -x, its front at x = 19.25, and a cyclist riding +y 0.45 m
  // in front of it: one cluster at the 0.5 m tolerance.
  const rt::test::SceneBox car{21.5, 2.0, 3.14159265358979323846, 4.5, 1.8, 1.5};
  const rt::test::SceneBox bike{18.5, 2.6, 0.5 * 3.14159265358979323846, 1.8, 0.6, 1.7};
  rt::test::add_box(pc, car, rng);
  const std::size_t car_points = pc.size();
  rt::test::add_box(pc, bike, rng);
  const std::size_t bike_points = pc.size() - car_points;
  rt::DetectionConfig cfg;
  rt::Detector det(cfg, pc.size(), 16);
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, {}, out, st);
  REQUIRE(out.size() == 1);  // one cluster without tracks
  std::vector<rt::TrackHint> hints(2);
  for (std::size_t k = 0; k < 2; ++k) {
    const rt::test::SceneBox& b = k == 0 ? car : bike;
    hints[k].box = {b.x, b.y, b.yaw, b.l, b.w};
    hints[k].num_points = static_cast<std::uint32_t>(k == 0 ? car_points : bike_points);
    hints[k].settled = true;
    hints[k].moving = true;
  }
  hints[0].vx = -3.0;
  hints[1].vy = 5.0;
  det.detect(pc, hints, out, st);
  REQUIRE(out.size() == 2);
  CHECK(st.shared == 2);
  for (const auto& d : out) {
    REQUIRE(d.track >= 0);
    const rt::test::SceneBox& b = d.track == 0 ? car : bike;
    CHECK(std::hypot(d.box.x - b.x, d.box.y - b.y) < 0.3);
    const double expected = static_cast<double>(d.track == 0 ? car_points : bike_points);
    CHECK(std::abs(static_cast<double>(d.num_points) - expected) <= 0.05 * expected);
  }
  SECTION("off: the box holding the group's centroid takes both") {
    cfg.share_min_points = 0;
    det.reconfigure(cfg);
    det.detect(pc, hints, out, st);
    REQUIRE(out.size() == 1);
    CHECK(st.shared == 0);
    CHECK(out[0].num_points == pc.size());
  }
  SECTION("boxes that overlap are one object tracked twice: no sharing") {
    hints[1].box = {19.6, 2.2, 0.5 * 3.14159265358979323846, 1.8, 0.6};  // reaching into the car's box
    det.detect(pc, hints, out, st);
    CHECK(st.shared == 0);
  }
  SECTION("a track of unknown size does not share") {
    hints[1].settled = false;
    det.detect(pc, hints, out, st);
    CHECK(st.shared == 0);
  }
}

TEST_CASE("A group in line with a moving track merges within in_line_merge_margin of its reach", "[detect][merge]") {
  std::mt19937 rng(17);
  PointCloud pc;
  // A bicycle riding away along +x: the rider (in the track's box) and, 0.7 m
  // behind the box's end, its rear wheel as a cluster of its own.
  rt::test::add_box(pc, {10.0, 0.0, 0.0, 0.8, 0.6, 1.7}, rng);
  const std::size_t rider = pc.size();
  rt::test::add_box(pc, {11.35, 0.0, 0.0, 0.5, 0.1, 0.7}, rng);
  REQUIRE(pc.size() - rider >= 5);
  rt::DetectionConfig cfg;
  rt::Detector det(cfg, pc.size(), 16);
  std::vector<rt::TrackHint> hints(1);
  hints[0].box = {10.0, 0.0, 0.0, 0.8, 0.6};
  hints[0].reach = hints[0].box;
  // The wheel is more than a quarter of the track's last detection: no
  // fragment (fragment_merge_margin does not apply), a part in line.
  hints[0].num_points = static_cast<std::uint32_t>(3 * (pc.size() - rider));
  hints[0].moving = true;
  hints[0].vx = 4.0;
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, hints, out, st);
  REQUIRE(out.size() == 1);
  CHECK(out[0].track == 0);
  CHECK(out[0].num_points == pc.size());
  SECTION("without the margin the wheel stays apart") {
    cfg.in_line_merge_margin = 0.0;
    det.reconfigure(cfg);
    det.detect(pc, hints, out, st);
    CHECK(out.size() == 2);
  }
  SECTION("beside the track (not in line) it stays apart") {
    hints[0].box.y = hints[0].reach.y = 0.9;
    det.detect(pc, hints, out, st);
    CHECK(out.size() == 2);
  }
}
