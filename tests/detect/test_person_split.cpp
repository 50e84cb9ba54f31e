// People walking together in one cluster: one detection per person, and the
// shapes that are not people (a car's side, a cyclist behind a pole) whole.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "detect/detector.hpp"
#include "detect/person_split.hpp"

using rt::PointCloud;

namespace {
// The face of a box that a sensor at the origin sees: points every `step`
// across the line of sight (width w) and in height, `depth` along it.
void add_face(PointCloud& pc, double x, double y, double w, double h, double step = 0.1, double z0 = 0.1) {
  const double r = std::hypot(x, y), ux = x / r, uy = y / r;
  for (double c = -0.5 * w; c <= 0.5 * w + 1e-9; c += step) {
    for (double z = z0; z <= h + 1e-9; z += step) {
      pc.push_back(static_cast<float>(x - c * uy), static_cast<float>(y + c * ux), static_cast<float>(z));
    }
  }
}

std::vector<std::uint32_t> all(const PointCloud& pc) {
  std::vector<std::uint32_t> ids(pc.size());
  for (std::uint32_t i = 0; i < ids.size(); ++i) ids[i] = i;
  return ids;
}

rt::PersonSplitter splitter() {
  rt::PersonSplitter s;
  s.configure({});
  return s;
}
}  // namespace

TEST_CASE("two people side by side, 0.4 m apart, are two parts", "[detect][person_split]") {
  PointCloud pc;
  add_face(pc, 12.0, -0.5, 0.5, 1.75);
  add_face(pc, 12.0, 0.4, 0.5, 1.75);
  auto s = splitter();
  const auto ids = all(pc);
  REQUIRE(s.split(pc, ids, {}) == 2);
  // The parts are the two bodies.
  for (std::size_t k = 0; k < ids.size(); ++k) CHECK(s.part_of(k) == (pc.y[ids[k]] < 0.0F ? s.part_of(0) : 1 - s.part_of(0)));
}

TEST_CASE("three people in a row are three parts, one person is none", "[detect][person_split]") {
  PointCloud pc;
  for (int i = 0; i < 3; ++i) add_face(pc, 9.0, -0.9 + 0.9 * i, 0.5, 1.7);
  auto s = splitter();
  CHECK(s.split(pc, all(pc), {}) == 3);
  PointCloud one;
  add_face(one, 9.0, 0.0, 0.5, 1.7);
  CHECK(s.split(one, all(one), {}) == 0);
}

TEST_CASE("what is not a group of people stays whole", "[detect][person_split]") {
  auto s = splitter();
  SECTION("a car's side: wider than a person, no gap") {
    PointCloud pc;
    add_face(pc, 10.0, 0.0, 4.5, 1.5);
    CHECK(s.split(pc, all(pc), {}) == 0);
  }
  SECTION("a cyclist broadside, behind a pole: the pole's shadow is no gap") {
    PointCloud pc;
    add_face(pc, 15.0, -0.6, 0.6, 1.75);
    add_face(pc, 15.0, 0.6, 0.6, 1.75);
    rt::ViewLimits open;
    CHECK(s.split(pc, all(pc), open) == 2);  // the control: without the pole these are two bodies
    rt::ViewLimits pole;
    pole.occluders.push_back({7.8, -0.2, 8.2, 0.2});
    CHECK(s.split(pc, all(pc), pole) == 0);
  }
  SECTION("a tree crown: no part reaches the ground") {
    PointCloud pc;
    add_face(pc, 10.0, -0.5, 0.5, 2.0, 0.1, 1.3);
    add_face(pc, 10.0, 0.4, 0.5, 2.0, 0.1, 1.3);
    CHECK(s.split(pc, all(pc), {}) == 0);
  }
  SECTION("one body's near and far ends, one behind the other") {
    PointCloud pc;
    add_face(pc, 10.0, 0.0, 0.5, 1.75);
    add_face(pc, 11.5, 0.0, 0.4, 1.75);
    CHECK(s.split(pc, all(pc), {}) == 0);
  }
}

TEST_CASE("the detector gives one detection per person of a group (and one without the model)", "[detect][person_split]") {
  PointCloud pc;
  add_face(pc, 12.0, -0.5, 0.5, 1.75);
  add_face(pc, 12.0, 0.4, 0.5, 1.75);
  rt::DetectionConfig config;
  std::vector<rt::Detection> out;
  rt::DetectorStats stats;
  {
    rt::Detector d(config, 4096, 64);
    d.detect(pc, {}, out, stats);
    REQUIRE(out.size() == 2);
    CHECK(stats.person_groups == 1);
    for (const auto& det : out) {
      CHECK(det.cylinder);
      CHECK(det.box.l < 0.8);
    }
  }
  config.person_split_tolerance = 0.0;  // the control: the clusterer alone joins them
  rt::Detector d(config, 4096, 64);
  d.detect(pc, {}, out, stats);
  CHECK(out.size() == 1);
  CHECK(stats.person_groups == 0);
}
