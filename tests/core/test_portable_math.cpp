// portable_math: the stages' erfc and norm2d, against glibc's.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/portable_math.hpp"

TEST_CASE("portable_math: erfc within 2e-13 of glibc's wherever it is a normal double", "[core]") {
  double worst = 0.0;
  for (double x = -6.0; x < 26.5; x += 0.0013) {
    const double want = std::erfc(x);
    if (want < 1e-290) continue;
    worst = std::max(worst, std::abs(rt::erfc(x) - want) / want);
  }
  CHECK(worst < 2e-13);
  CHECK(rt::erfc(0.0) == 1.0);
  CHECK(rt::erfc(27.0) == 0.0);
  CHECK(rt::erfc(-40.0) == 2.0);
  CHECK(std::isnan(rt::erfc(std::nan(""))));
}

TEST_CASE("portable_math: norm2d is sqrt(x^2 + y^2)", "[core]") {
  CHECK(rt::norm2d(3.0, 4.0) == 5.0);
  CHECK(rt::norm2d(-3.0, 0.0) == 3.0);
  CHECK(rt::norm2d(0.1, 0.2) == Approx(std::hypot(0.1, 0.2)).epsilon(1e-15));
}
