#include <catch2/catch.hpp>

#include "track/classifier.hpp"

using rt::ObjectClass;

namespace {
double p(const rt::ClassVector& c, ObjectClass k) { return c[static_cast<std::size_t>(k)]; }
}  // namespace

TEST_CASE("Length posteriors follow the figure length_classification", "[track][class]") {
  const rt::TrackingConfig cfg;
  // At each class mean (σ_d̃ small) that class dominates the length posterior.
  CHECK(rt::argmax_class(rt::classify_dimension(cfg, 0, 1.0, 0.05)) == ObjectClass::kPedestrian);
  CHECK(rt::argmax_class(rt::classify_dimension(cfg, 0, 1.8, 0.05)) == ObjectClass::kCyclist);
  CHECK(rt::argmax_class(rt::classify_dimension(cfg, 0, 4.8, 0.05)) == ObjectClass::kCar);
  CHECK(rt::argmax_class(rt::classify_dimension(cfg, 0, 12.0, 0.05)) == ObjectClass::kTruck);
  // Motorcycle (2.2 ± 0.5) is the broad one next to the cyclist: it wins just above the cyclist's range.
  CHECK(rt::argmax_class(rt::classify_dimension(cfg, 0, 2.9, 0.05)) == ObjectClass::kMotorcycle);
  // The curves sum to one and cross between neighbouring means.
  double prev_ped = 1.0, prev_truck = 0.0;
  for (double l = 0.6; l <= 14.0; l += 0.1) {
    const auto c = rt::classify_dimension(cfg, 0, l, 0.05);
    double s = 0.0;
    for (double v : c) s += v;
    CHECK(s == Approx(1.0));
    if (l >= 1.0) {
      CHECK(p(c, ObjectClass::kPedestrian) <= prev_ped + 1e-9);  // falls beyond its mean
      prev_ped = p(c, ObjectClass::kPedestrian);
    }
    if (l >= 6.5 && l <= 12.0) {
      CHECK(p(c, ObjectClass::kTruck) >= prev_truck - 1e-9);  // rises from beyond the car up to its mean
      prev_truck = p(c, ObjectClass::kTruck);
    }
  }
  const auto mid = rt::classify_dimension(cfg, 0, 1.4, 0.05);  // between pedestrian 1.0 and cyclist 1.8
  CHECK(p(mid, ObjectClass::kPedestrian) > 0.2);
  CHECK(p(mid, ObjectClass::kCyclist) > 0.2);
}

TEST_CASE("A larger σ of the estimate flattens the posterior", "[track][class]") {
  const rt::TrackingConfig cfg;
  const auto sharp = rt::classify_dimension(cfg, 0, 4.8, 0.05);
  const auto blurred = rt::classify_dimension(cfg, 0, 4.8, 2.0);
  CHECK(p(blurred, ObjectClass::kCar) < p(sharp, ObjectClass::kCar));
}

TEST_CASE("Length and width combine, 'other' takes boxes that fit no class", "[track][class]") {
  const rt::TrackingConfig cfg;
  CHECK(rt::argmax_class(rt::classify(cfg, 4.6, 0.1, 1.8, 0.1, -1.0)) == ObjectClass::kCar);
  CHECK(rt::argmax_class(rt::classify(cfg, 0.6, 0.1, 0.5, 0.1, -1.0)) == ObjectClass::kPedestrian);
  CHECK(rt::argmax_class(rt::classify(cfg, 1.8, 0.1, 0.6, 0.1, -1.0)) == ObjectClass::kCyclist);
  CHECK(rt::argmax_class(rt::classify(cfg, 11.0, 0.3, 2.5, 0.1, -1.0)) == ObjectClass::kTruck);
  CHECK(rt::argmax_class(rt::classify(cfg, 7.5, 0.1, 1.0, 0.1, -1.0)) == ObjectClass::kOther);  // a 7.5 m x 1 m hedge
  // Speed: a 1 m long object at 7 m/s is no pedestrian.
  const auto slow = rt::classify(cfg, 1.0, 0.1, 0.6, 0.1, 1.5);
  const auto fast = rt::classify(cfg, 1.0, 0.1, 0.6, 0.1, 7.0);
  CHECK(rt::argmax_class(slow) == ObjectClass::kPedestrian);
  CHECK(rt::argmax_class(fast) != ObjectClass::kPedestrian);
  CHECK(p(fast, ObjectClass::kPedestrian) < 0.1 * p(slow, ObjectClass::kPedestrian));
}

TEST_CASE("The smoothed class keeps a cyclist through a short face-on view", "[track][class]") {
  const rt::TrackingConfig cfg;
  rt::ClassVector s{};
  s[static_cast<std::size_t>(ObjectClass::kOther)] = 1.0;
  for (int k = 0; k < 30; ++k) rt::smooth_classes(s, rt::classify(cfg, 1.8, 0.1, 0.6, 0.1, 5.0), cfg.class_smoothing);
  CHECK(rt::argmax_class(s) == ObjectClass::kCyclist);
  // Riding toward the sensor: seen face on for 0.5 s, the box is pedestrian-sized.
  int flips = 0;
  for (int k = 0; k < 5; ++k) {
    const auto inst = rt::classify(cfg, 0.9, 0.1, 0.6, 0.1, -1.0);
    CHECK(rt::argmax_class(inst) == ObjectClass::kPedestrian);
    rt::smooth_classes(s, inst, cfg.class_smoothing);
    flips += rt::argmax_class(s) != ObjectClass::kCyclist ? 1 : 0;
  }
  CHECK(flips == 0);
}

TEST_CASE("Classification: height tells a truck seen in part from a car", "[track][classifier]") {
  const rt::TrackingConfig cfg;
  const auto truck = static_cast<std::size_t>(ObjectClass::kTruck);
  // 6 m of a 12 m truck (the rest cut by the range limit), 2.5 m wide: by
  // length and width alone a car (p 0.49, truck 0.12); its 3.5 m top makes
  // it a truck (0.51; "other", the flat density, 0.49, no car left).
  const auto flat = rt::classify(cfg, 6.0, 0.2, 2.5, 0.1, -1.0);
  const auto tall = rt::classify(cfg, 6.0, 0.2, 2.5, 0.1, -1.0, 3.5, 0.1);
  CHECK(rt::argmax_class(flat) == ObjectClass::kCar);
  CHECK(rt::argmax_class(tall) == ObjectClass::kTruck);
  CHECK(tall[truck] > flat[truck] + 0.3);
  // A 5 m, 1.5 m high box is a car whether or not the height is used.
  CHECK(rt::argmax_class(rt::classify(cfg, 5.0, 0.2, 1.9, 0.1, -1.0)) == ObjectClass::kCar);
  CHECK(rt::argmax_class(rt::classify(cfg, 5.0, 0.2, 1.9, 0.1, -1.0, 1.5, 0.1)) == ObjectClass::kCar);
  // A 4.6 x 1.9 m box 3.4 m high is no car.
  CHECK(rt::argmax_class(rt::classify(cfg, 4.6, 0.2, 1.9, 0.1, -1.0, 3.4, 0.1)) != ObjectClass::kCar);
}

TEST_CASE("A hidden length (riding along the line of sight) is a lower bound: speed tells a cyclist from a walker",
          "[track][class]") {
  const rt::TrackingConfig cfg;
  // Face-on, only the front is seen: 0.5 m long, 0.5 m wide, 1.75 m high.
  const double l = 0.5, w = 0.5, h = 1.75, sd = 0.08;
  // Seen as the true length, any speed: the front of a cyclist looks like a person.
  CHECK(rt::argmax_class(rt::classify(cfg, l, sd, w, sd, 4.5, h, sd)) == ObjectClass::kPedestrian);
  // Hidden: P(L >= 0.5) leaves the length open, the speed decides.
  const auto riding = rt::classify(cfg, l, sd, w, sd, 4.5, h, sd, true);
  CHECK(rt::argmax_class(riding) == ObjectClass::kCyclist);
  const auto walking = rt::classify(cfg, l, sd, w, sd, 1.3, h, sd, true);
  CHECK(rt::argmax_class(walking) == ObjectClass::kPedestrian);
  CHECK(p(walking, ObjectClass::kPedestrian) > 0.6);
  // A lower bound never rules a class out from below: P(L >= l) of a truck is ~1.
  const auto lb = rt::classify_dimension(cfg, 0, 0.5, sd, true);
  CHECK(p(lb, ObjectClass::kTruck) == Approx(p(lb, ObjectClass::kCar)).epsilon(0.01));
  // A car seen face-on, 2 m of it (hood and roof from the pole): still a car.
  CHECK(rt::argmax_class(rt::classify(cfg, 2.0, sd, 1.8, sd, 8.0, 1.5, sd, true)) == ObjectClass::kCar);
}

TEST_CASE("Classification: the expected length of a hidden extent", "[track][class]") {
  const rt::TrackingConfig cfg;
  const auto& truck = cfg.class_priors[static_cast<std::size_t>(rt::ObjectClass::kTruck)];
  const auto& car = cfg.class_priors[static_cast<std::size_t>(rt::ObjectClass::kCar)];
  rt::ClassVector c{};
  c[static_cast<std::size_t>(rt::ObjectClass::kTruck)] = 1.0;
  // Far below the prior the truncation does not matter: the prior's mean.
  CHECK(rt::expected_extent(cfg, c, 0, 0.5) == Approx(truck.length_mean).margin(1e-3));
  // At the mean: mu + sigma phi(0) / 0.5 = mu + 0.798 sigma.
  CHECK(rt::expected_extent(cfg, c, 0, truck.length_mean) == Approx(truck.length_mean + 0.7979 * truck.length_std).epsilon(1e-3));
  // Far beyond it: what is seen.
  CHECK(rt::expected_extent(cfg, c, 0, 40.0) == Approx(40.0).epsilon(1e-6));
  // A mixture: the classes' means weighted; "other" adds what is seen.
  c = {};
  c[static_cast<std::size_t>(rt::ObjectClass::kCar)] = 0.5;
  c[static_cast<std::size_t>(rt::ObjectClass::kOther)] = 0.5;
  CHECK(rt::expected_extent(cfg, c, 0, 0.5) == Approx(0.5 * car.length_mean + 0.25).margin(1e-3));
  // Never less than what is seen, whatever the class.
  c = {};
  c[static_cast<std::size_t>(rt::ObjectClass::kPedestrian)] = 1.0;
  CHECK(rt::expected_extent(cfg, c, 0, 3.0) >= 3.0);
  CHECK(rt::expected_extent(cfg, c, 1, 0.1) == Approx(cfg.class_priors[0].width_mean).margin(1e-2));
}
