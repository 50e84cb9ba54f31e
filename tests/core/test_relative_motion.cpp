// relative_motion: the along/across decomposition behind "one body".
#include <catch2/catch.hpp>

#include "core/relative_motion.hpp"

TEST_CASE("relative_motion: along and across the mean velocity, speed and velocity difference", "[core]") {
  // b 3 m behind a and 0.4 m to its side, both going +x at about 5 m/s.
  const rt::PlanarMotion a{10.0, 2.0, 5.0, 0.2}, b{7.0, 2.4, 5.0, -0.2};
  const auto r = rt::relative_motion(a, b);
  CHECK(r.speed == Approx(5.0));
  CHECK(r.dv == Approx(0.4));
  CHECK(r.along == Approx(3.0));
  CHECK(r.lateral == Approx(0.4));
  // Symmetric in a and b.
  const auto s = rt::relative_motion(b, a);
  CHECK(s.along == Approx(r.along));
  CHECK(s.lateral == Approx(r.lateral));
}

TEST_CASE("relative_motion: a diagonal motion and no motion at all", "[core]") {
  const double k = std::sqrt(0.5);
  const auto r = rt::relative_motion({2.0, 2.0, 3.0 * k, 3.0 * k}, {0.0, 0.0, 3.0 * k, 3.0 * k});
  CHECK(r.along == Approx(2.0 * std::sqrt(2.0)));
  CHECK(r.lateral == Approx(0.0).margin(1e-12));
  const auto still = rt::relative_motion({1.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0});
  CHECK(still.speed == 0.0);
  CHECK(still.along == 0.0);  // no motion: no axis to measure along
}
