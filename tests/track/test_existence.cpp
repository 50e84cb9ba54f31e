#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "track/existence.hpp"

TEST_CASE("Existence factors: age logistic and association rate", "[track][existence]") {
  const rt::TrackingConfig cfg;
  rt::TrackHistory h;
  for (int i = 0; i < 10; ++i) {
    rt::HistorySample s;
    s.associated = i % 2 == 0;
    s.aspect = 2.5;
    s.volume = 12.0;
    s.vx = 5.0;
    h.push(s);
  }
  const auto e = rt::existence(cfg, 5, h);
  CHECK(e.f[0] == Approx(0.5));   // N = N_offset
  CHECK(e.f[1] == Approx(0.25));  // the association rate 0.5, squared
  CHECK(e.f[2] == Approx(1.0));
  CHECK(e.f[3] == Approx(1.0));
  CHECK(e.f[4] == Approx(1.0));
  const auto e_old = rt::existence(cfg, 30, h);
  CHECK(e_old.f[0] > 0.99);
  double wsum = 0.0;
  for (double w : cfg.existence_weights) wsum += w;
  CHECK(wsum == Approx(1.0));
}

TEST_CASE("Existence: steady track > 0.5 within ten frames, flickering one < 0.35", "[track][existence]") {
  const rt::TrackingConfig cfg;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  rt::TrackHistory steady, flicker;
  double p_steady_10 = 0.0, max_flicker_late = 0.0, sum_flicker = 0.0;
  int n_flicker = 0;
  int first_above = -1;
  for (int n = 1; n <= 60; ++n) {
    rt::HistorySample s;
    s.associated = true;
    s.aspect = 2.5 + 0.02 * (u(rng) - 0.5);
    s.volume = 12.0 + 0.2 * (u(rng) - 0.5);
    s.vx = 10.0 + 0.2 * (u(rng) - 0.5);
    s.yaw_rate = 0.02 * (u(rng) - 0.5);
    steady.push(s);
    const double p = rt::existence(cfg, static_cast<std::size_t>(n), steady).p;
    if (first_above < 0 && p > 0.5) first_above = n;
    if (n == 10) p_steady_10 = p;
    // Vegetation: seen in one frame of three, its box and motion jump.
    rt::HistorySample f;
    f.associated = n % 3 == 0;
    f.aspect = 0.5 + 2.5 * u(rng);
    f.volume = 0.5 + 4.0 * u(rng);
    f.vx = 3.0 * (u(rng) - 0.5) * 2.0;
    f.vy = 3.0 * (u(rng) - 0.5) * 2.0;
    f.yaw_rate = 2.0 * (u(rng) - 0.5) * 2.0;
    flicker.push(f);
    if (n >= 10) {  // after its first second
      const double pf = rt::existence(cfg, static_cast<std::size_t>(n), flicker).p;
      max_flicker_late = std::max(max_flicker_late, pf);
      sum_flicker += pf;
      ++n_flicker;
    }
  }
  const double mean_flicker = sum_flicker / n_flicker;
  INFO("steady first above 0.5 at frame " << first_above << ", p@10 " << p_steady_10 << ", flicker mean " << mean_flicker
                                          << " max " << max_flicker_late);
  CHECK(first_above > 0);
  CHECK(first_above <= 10);
  CHECK(p_steady_10 > 0.5);
  CHECK(mean_flicker < 0.35);
  CHECK(max_flicker_late < 0.42);
}

namespace {
// A fragment: a steady box associated in its first three frames, then
// coasting for three. The highest p_e over those six frames.
double fragment_peak(int min_frames) {
  rt::TrackingConfig cfg;
  cfg.existence_min_frames = min_frames;
  rt::TrackHistory h;
  double peak = 0.0;
  for (int n = 1; n <= 6; ++n) {
    rt::HistorySample s;
    s.associated = n <= 3;
    s.aspect = 1.2;
    s.volume = 0.6;
    s.vx = 1.0;
    h.push(s);
    peak = std::max(peak, rt::existence(cfg, static_cast<std::size_t>(n), h).p);
  }
  return peak;
}
}  // namespace

TEST_CASE("Existence: a cluster seen for three frames is never a sure object", "[track][existence]") {
  // The default: the association rate of a young track is over 10 frames,
  // the ones before its birth without an association.
  const double p = fragment_peak(rt::TrackingConfig{}.existence_min_frames);
  INFO("highest p_e of the fragment " << p);
  CHECK(rt::TrackingConfig{}.existence_min_frames == 10);
  CHECK(p < 0.5);
  // Control: the fraction of its own history (the paper's reading) makes it
  // sure from its second frame.
  const double control = fragment_peak(1);
  INFO("control " << control);
  CHECK(control > 0.75);
}
