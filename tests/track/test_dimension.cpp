#include <catch2/catch.hpp>

#include <algorithm>
#include <utility>

#include <cmath>
#include <random>

#include "track/dimension_estimator.hpp"

TEST_CASE("Inverse sensor model p_d as drawn in the figure", "[track][dim]") {
  const double pmax = 0.9, pmin = 0.1, s = 0.2;
  CHECK(rt::inverse_sensor_model(3.0, 3.0, s, pmax, pmin) == Approx(0.5));
  CHECK(rt::inverse_sensor_model(0.5, 3.0, s, pmax, pmin) == Approx(pmax).margin(1e-4));
  CHECK(rt::inverse_sensor_model(6.0, 3.0, s, pmax, pmin) == Approx(pmin).margin(1e-4));
  // Continuous at d̃ and monotone decreasing.
  CHECK(rt::inverse_sensor_model(3.0 - 1e-7, 3.0, s, pmax, pmin) ==
        Approx(rt::inverse_sensor_model(3.0 + 1e-7, 3.0, s, pmax, pmin)).margin(1e-5));
  double prev = 1.0;
  for (double d = 0.0; d < 6.0; d += 0.05) {
    const double p = rt::inverse_sensor_model(d, 3.0, s, pmax, pmin);
    CHECK(p <= prev + 1e-12);
    prev = p;
  }
}

TEST_CASE("Length estimation (figure length_estimation): 3.0 m with noise and outliers", "[track][dim]") {
  // True length 3.0 m; measurements with 0.15 m noise and every 7th one an outlier (1.2 or 5.5 m).
  std::mt19937 rng(2024);
  std::normal_distribution<double> noise(0.0, 0.15);
  rt::DimensionModel m;  // Δd 0.1 m, α = 0.92, P_max 0.9, P_min 0.1
  rt::DimensionGrid g;
  g.reset(m);
  const double sigma0 = g.stddev();
  double sigma_at_5 = 0.0;
  double max_dev_late = 0.0;
  for (int k = 1; k <= 40; ++k) {  // 4 s at 10 Hz
    double d = 3.0 + noise(rng);
    if (k % 7 == 0) d = (k % 14 == 0) ? 5.5 : 1.2;
    g.update(d, 0.25, m);
    if (k == 5) sigma_at_5 = g.stddev();
    if (k >= 20) max_dev_late = std::max(max_dev_late, std::abs(g.mean() - 3.0));
  }
  INFO("final " << g.mean() << " +- " << g.stddev() << ", sigma0 " << sigma0 << ", sigma@5 " << sigma_at_5);
  CHECK(std::abs(g.mean() - 3.0) < 0.2);  // converged
  CHECK(max_dev_late < 0.45);             // an outlier moves it, it does not capture it
  CHECK(g.stddev() < sigma0 / 10.0);      // σ shrinks from the uninformed grid
  CHECK(g.stddev() <= sigma_at_5 + 1e-9);
  CHECK(g.stddev() < 0.4);
}

TEST_CASE("Forgetting factor: the estimate adapts to a consistent change in size", "[track][dim]") {
  rt::DimensionModel m;
  rt::DimensionGrid g;
  g.reset(m);
  for (int k = 0; k < 30; ++k) g.update(2.0, 0.25, m);
  CHECK(g.mean() == Approx(2.0).margin(0.15));
  for (int k = 0; k < 30; ++k) g.update(4.5, 0.25, m);  // the object grows into the FOV
  CHECK(g.mean() == Approx(4.5).margin(0.2));
  // Without forgetting (α = 1) the estimate locks far from the new size.
  rt::DimensionModel lock = m;
  lock.alpha = 1.0;
  rt::DimensionGrid h;
  h.reset(lock);
  for (int k = 0; k < 30; ++k) h.update(2.0, 0.25, lock);
  for (int k = 0; k < 10; ++k) h.update(4.5, 0.25, lock);
  rt::DimensionGrid f;
  f.reset(m);
  for (int k = 0; k < 30; ++k) f.update(2.0, 0.25, m);
  for (int k = 0; k < 10; ++k) f.update(4.5, 0.25, m);
  CHECK(std::abs(f.mean() - 4.5) < std::abs(h.mean() - 4.5));
}

namespace {
// A length grid (d_max 20 m) and a width grid (5 m) after n updates with
// these sides, then swapped (a 90 deg turn).
std::pair<rt::DimensionGrid, rt::DimensionGrid> swapped(double l_meas, double w_meas, int n) {
  rt::DimensionModel ml, mw;
  mw.d_max = 5.0;
  rt::DimensionGrid l, w;
  l.reset(ml);
  w.reset(mw);
  for (int k = 0; k < n; ++k) {
    l.update(l_meas, 0.25, ml);
    w.update(w_meas, 0.25, mw);
  }
  l.swap(w);
  return {l, w};
}
}  // namespace

TEST_CASE("Swapping l and w grids keeps both estimates", "[track][dim]") {
  const auto [l, w] = swapped(1.8, 4.4, 20);
  CHECK(l.mean() == Approx(4.4).margin(0.15));
  CHECK(w.mean() == Approx(1.8).margin(0.15));
  CHECK(l.cells() == 200);
  CHECK(w.cells() == 50);
}

TEST_CASE("A width held at its grid's end becomes a length of that size when swapped", "[track][dim]") {
  // A merged cluster 7.8 m wide: the width grid (d_max 5 m) saturates at its
  // end. Turned 90 deg, the 20 m length grid must read about 5 m, not 20 m.
  const auto [l, w] = swapped(2.0, 7.8, 8);
  CHECK(l.mean() == Approx(5.0).margin(0.2));
  CHECK(w.mean() == Approx(2.0).margin(0.15));
}

namespace {
// A side coming into view: measured 0.5 m, then 0.7 m longer every frame up
// to 10 m (a truck entering at 7 m/s), then 10 m. Returns the largest
// shortfall of the estimate behind the measurement over the growth.
double growth_lag(bool lower_bound) {
  rt::DimensionModel m;
  rt::DimensionGrid g;
  g.reset(m);
  double worst = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double meas = std::min(10.0, 0.5 + 0.7 * k);
    if (lower_bound && meas > g.mean()) {
      g.update_lower_bound(meas, 0.25, m);
    } else {
      g.update(meas, 0.25, m);
    }
    if (k >= 3) worst = std::max(worst, meas - g.mean());
  }
  CHECK(g.mean() == Approx(10.0).margin(0.3));
  return worst;
}
}  // namespace

TEST_CASE("A lower-bound side coming into view is followed without the forgetting lag", "[track][dim]") {
  const double lag = growth_lag(true);
  INFO("largest shortfall with the lower-bound update: " << lag << " m");
  CHECK(lag < 0.6);
  // Control: the plain update lags the forgetting factor's ~8 frames behind.
  const double control = growth_lag(false);
  INFO("control: " << control << " m");
  CHECK(control > 3.0);
}

TEST_CASE("A lower-bound update below the estimate clears nothing", "[track][dim]") {
  rt::DimensionModel m;
  rt::DimensionGrid a, b;
  a.reset(m);
  b.reset(m);
  for (int k = 0; k < 20; ++k) {
    a.update(4.5, 0.25, m);
    b.update(4.5, 0.25, m);
  }
  a.update_lower_bound(2.0, 0.25, m);
  b.update(2.0, 0.25, m);
  CHECK(a.mean() == Approx(b.mean()).margin(1e-9));
  CHECK(a.stddev() == Approx(b.stddev()).margin(1e-9));
}
