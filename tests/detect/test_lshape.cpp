#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "detect/box_fitting.hpp"
#include "detect/detector.hpp"
#include "track/observer_scene.hpp"

using rt::PointCloud;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// The smallest angle between two box headings modulo 180 deg.
double axis_error(double a, double b) { return std::abs(std::remainder(a - b, kPi)); }

rt::Detection fit_one(const PointCloud& pc, const std::vector<rt::TrackHint>& hints = {}) {
  rt::DetectionConfig cfg;
  rt::Detector det(cfg, pc.size() + 1, 8);
  std::vector<rt::Detection> out;
  rt::DetectorStats st;
  det.detect(pc, hints, out, st);
  REQUIRE(out.size() == 1);
  return out[0];
}
}  // namespace

TEST_CASE("L-shape fit property sweep: yaw, size and partial visibility (seeded)", "[detect][lshape]") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> uyaw(0.0, 2.0 * kPi), upos(8.0, 25.0), uang(-0.9, 0.9);
  struct Size {
    double l, w, h;
  };
  const Size sizes[] = {{4.5, 1.8, 1.5}, {3.8, 1.7, 1.4}, {5.5, 2.0, 1.9}, {10.0, 2.5, 3.2}, {2.2, 0.8, 1.3}};
  int cases = 0;
  double worst_full = 0.0, worst_partial = 0.0;
  for (const Size& s : sizes) {
    for (int k = 0; k < 24; ++k) {
      const double r = upos(rng), a = uang(rng);
      rt::test::SceneBox b{r * std::cos(a), r * std::sin(a), uyaw(rng), s.l, s.w, s.h};
      for (const double vis : {1.0, 0.6}) {
        PointCloud pc;
        rt::test::add_box(pc, b, rng, 0.1, 0.02, vis);
        const rt::Detection d = fit_one(pc);
        ++cases;
        if (d.cylinder) {  // only a small object seen end-on may fall below d_min
          CHECK(s.l * s.w < 2.0);
          continue;
        }
        // New objects: yaw in [0, 180) and w <= l.
        CHECK(d.box.yaw >= -1e-9);
        CHECK(d.box.yaw < kPi + 1e-9);
        CHECK(d.box.w <= d.box.l + 1e-9);
        // The measured box never sticks out of the true box by more than the
        // noise and what a heading error of ~1 deg adds over the other side.
        CHECK(d.box.l <= s.l + 0.1 + 0.02 * s.w);
        CHECK(d.box.w <= s.w + 0.1 + 0.02 * s.l);
        // Heading modulo 180 deg (or modulo 90 deg, when a side is hidden and l/w swap).
        const double e180 = axis_error(d.box.yaw, b.yaw);
        const double e90 = std::min(e180, axis_error(d.box.yaw + 0.5 * kPi, b.yaw));
        if (vis == 1.0) {
          worst_full = std::max(worst_full, e90);
          CHECK(e90 < 3.0 * kDeg);
        } else {
          worst_partial = std::max(worst_partial, e90);
          CHECK(e90 < 5.0 * kDeg);
        }
      }
    }
  }
  INFO("worst heading error full " << worst_full / kDeg << " deg, partial " << worst_partial / kDeg << " deg");
  CHECK(cases == 240);
}

TEST_CASE("A fully visible car gets its true size and centre", "[detect][lshape]") {
  std::mt19937 rng(1);
  for (const double yaw_deg : {-60.0, -10.0, 0.0, 25.0, 45.0, 80.0, 135.0}) {
    const rt::test::SceneBox b{15.0, 4.0, yaw_deg * kDeg, 4.6, 1.8, 1.5};
    PointCloud pc;
    rt::test::add_box(pc, b, rng, 0.1, 0.01);
    const rt::Detection d = fit_one(pc);
    CHECK(axis_error(d.box.yaw, b.yaw) < 2.0 * kDeg);
    CHECK(d.box.l == Approx(4.6).margin(0.12));
    CHECK(d.box.w == Approx(1.8).margin(0.12));
    CHECK(std::hypot(d.box.x - b.x, d.box.y - b.y) < 0.12);
    CHECK(d.height == Approx(1.5).margin(0.05));
  }
}

TEST_CASE("An associated cluster is fitted within θ_track ± Δθ with l along the track", "[detect][lshape]") {
  std::mt19937 rng(2);
  // The car's true heading is 100 deg; a new-object fit returns yaw mod 180 with l >= w.
  const rt::test::SceneBox b{14.0, -3.0, 100.0 * kDeg, 4.5, 1.8, 1.5};
  PointCloud pc;
  rt::test::add_box(pc, b, rng);
  std::vector<rt::TrackHint> hints(1);
  // A track heading the opposite way (-80 deg): the fit must stay near -80, not jump to 100.
  hints[0].box = {14.0, -3.0, -84.0 * kDeg, 4.5, 1.8};
  const rt::Detection d = fit_one(pc, hints);
  CHECK(d.track == 0);
  CHECK(std::abs(std::remainder(d.box.yaw - (-80.0 * kDeg), 2.0 * kPi)) < 3.0 * kDeg);
  CHECK(d.box.l == Approx(4.5).margin(0.15));
  // A track whose heading is the car's width axis keeps l along its own heading (no swap).
  hints[0].box = {14.0, -3.0, 10.0 * kDeg, 1.8, 4.5};
  const rt::Detection d2 = fit_one(pc, hints);
  CHECK(std::abs(std::remainder(d2.box.yaw - 10.0 * kDeg, 2.0 * kPi)) < 3.0 * kDeg);
  CHECK(d2.box.l == Approx(1.8).margin(0.15));
}

TEST_CASE("Cylinder fit for small clusters and for pedestrian tracks", "[detect][cylinder]") {
  std::mt19937 rng(3);
  PointCloud pc;
  rt::test::add_person(pc, 9.0, 2.0, rng);
  const rt::Detection d = fit_one(pc);
  CHECK(d.cylinder);
  CHECK(d.box.yaw == 0.0);  // paper: θ = 0 for a new cylinder
  CHECK(d.box.l == d.box.w);
  CHECK(d.box.l < 0.7);
  CHECK(std::hypot(d.box.x - 9.0, d.box.y - 2.0) < 0.3);
  // A car-sized cluster is not a cylinder, unless its track is classed pedestrian.
  PointCloud car;
  rt::test::add_box(car, {12.0, 0.0, 0.3, 4.5, 1.8, 1.5}, rng);
  CHECK_FALSE(fit_one(car).cylinder);
  std::vector<rt::TrackHint> hints(1);
  hints[0].box = {12.0, 0.0, 0.3, 4.5, 1.8};
  hints[0].cylinder = true;
  const rt::Detection dc = fit_one(car, hints);
  CHECK(dc.cylinder);
  CHECK(dc.box.yaw == Approx(0.3));  // the track's heading is kept
}

TEST_CASE("wrap_angle maps every angle into the half-open interval from -pi (excluded) to pi", "[detect]") {
  CHECK(rt::wrap_angle(3.0 * kPi) == Approx(kPi));
  CHECK(rt::wrap_angle(-kPi) == Approx(kPi));
  CHECK(rt::wrap_angle(0.1 - 4.0 * kPi) == Approx(0.1));
}

TEST_CASE("boxes_overlap agrees with a dense point test, swept over yaw, size and offset", "[detect][overlap]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-4.0, 4.0), yaw(-kPi, kPi), side(0.2, 5.0);
  // Both grow by `m` (negative: shrink); a sample of A's area inside B means they overlap.
  auto sampled = [](const rt::Box2& a, const rt::Box2& b, double m) {
    const double ca = std::cos(a.yaw), sa = std::sin(a.yaw), cb = std::cos(b.yaw), sb = std::sin(b.yaw);
    for (int i = 0; i <= 60; ++i) {
      for (int j = 0; j <= 60; ++j) {
        const double u = (i / 60.0 - 0.5) * (a.l + 2 * m), v = (j / 60.0 - 0.5) * (a.w + 2 * m);
        const double x = a.x + u * ca - v * sa - b.x, y = a.y + u * sa + v * ca - b.y;
        if (std::abs(x * cb + y * sb) <= 0.5 * b.l + m && std::abs(-x * sb + y * cb) <= 0.5 * b.w + m) return true;
      }
    }
    return false;
  };
  int both = 0, neither = 0;
  for (int k = 0; k < 400; ++k) {
    const rt::Box2 a{pos(rng), pos(rng), yaw(rng), side(rng), side(rng)};
    const rt::Box2 b{pos(rng), pos(rng), yaw(rng), side(rng), side(rng)};
    const double m = k % 2 == 0 ? 0.0 : 0.3;
    const bool sat = rt::boxes_overlap(a, b, m);
    CHECK(sat == rt::boxes_overlap(b, a, m));  // symmetric
    // The sampling misses slivers thinner than its step: compare only where
    // the boxes, shrunk or grown by 0.1 m, agree with each other.
    const bool grown = sampled(a, b, m + 0.1), shrunk = sampled(a, b, m - 0.1);  // sides >= 0.2 m
    if (shrunk) CHECK(sat);
    if (!grown) CHECK_FALSE(sat);
    both += sat ? 1 : 0;
    neither += sat ? 0 : 1;
  }
  CHECK(both > 50);  // the sweep covers both outcomes
  CHECK(neither > 50);
}
