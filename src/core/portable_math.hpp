// Functions whose results are the same bits on x86-64 and on arm64.
//
// glibc computes some functions with other instruction sequences on each ISA:
// its generic C code (erfc, hypot among them) is compiled with fused
// multiply-adds on arm64 and without them on x86-64, so the last bits of the
// result differ for the same argument. The stages use these instead: plain
// multiplies, adds, divides and sqrt (one rounding each, -ffp-contract=off) and
// std::exp, which gives the same bits on both ISAs (x86-64 with FMA: glibc's
// FMA variant is the one chosen).
#pragma once

#include <cmath>

namespace rt {

// sqrt(x² + y²) for the stages' lengths and speeds (no overflow handling: the
// arguments are metres and metres per second).
inline double norm2d(double x, double y) noexcept { return std::sqrt(x * x + y * y); }

namespace detail {
// erfc(x) for x >= 0 (not NaN).
inline double erfc_nonnegative(double x) noexcept {
  if (x >= 27.0) return 0.0;
  constexpr double kInvSqrtPi = 0.56418958354775628695;  // 1 / sqrt(pi)
  const double x2 = x * x;
  if (x < 2.0) {
    // erf(x) = 2x/sqrt(pi) e^(-x²) sum_n (2x²)^n / (1 3 5 ... (2n+1)): every term positive.
    double term = 1.0, sum = 1.0;
    for (int n = 1; n < 100 && term > 1e-17 * sum; ++n) {
      term *= 2.0 * x2 / (2.0 * n + 1.0);
      sum += term;
    }
    return 1.0 - 2.0 * kInvSqrtPi * x * std::exp(-x2) * sum;
  }
  // erfc(x) = e^(-x²)/sqrt(pi) / (x + (1/2)/(x + 1/(x + (3/2)/(x + ...)))), from the 80th term up.
  double t = x;
  for (int k = 80; k >= 1; --k) t = x + 0.5 * k / t;
  return kInvSqrtPi * std::exp(-x2) / t;
}
}  // namespace detail

// The complementary error function: relative error below 2e-13 wherever erfc(x)
// is a normal double, 0 from x = 27 on; erfc(-x) = 2 - erfc(x).
inline double erfc(double x) noexcept {
  if (std::isnan(x)) return x;
  return x < 0.0 ? 2.0 - detail::erfc_nonnegative(-x) : detail::erfc_nonnegative(x);
}

}  // namespace rt
