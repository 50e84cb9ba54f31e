// One dimension (l, w or h) of a track as a 1D grid map with binary Bayes
// updates (paper, section "Dimension Estimation", after Aeberhard 2017).
// Cell j (midpoint d_j) holds the log-odds L_j that the object is at least as
// large as d_j; P(d <= d_j) = 1 / (1 + exp(L_j)). Update:
//   L_j <- logit(p_d(d_j | d̃, σ)) + α L_j
// with the inverse sensor model p_d of the figure "dimension_estimation" (the
// text's equation is garbled, see NOTES.md): P_max far below the measured
// d̃, P_ref = 0.5 at d̃, P_min far above it, a logistic step of width σ.
// Fixed capacity (kMaxCells): no allocation.
#pragma once

#include <array>
#include <cstddef>

namespace rt {

struct DimensionModel {
  double cell = 0.1;    // [m] Δd
  double d_max = 20.0;  // [m]
  double alpha = 0.92;  // forgetting factor
  double p_max = 0.9;
  double p_min = 0.1;
};

// The inverse sensor model p_d(d_j | d̃, σ) of the figure (P_ref = 0.5).
double inverse_sensor_model(double d_j, double d_meas, double sigma, double p_max, double p_min) noexcept;

class DimensionGrid {
 public:
  static constexpr std::size_t kMaxCells = 256;

  void reset(const DimensionModel& m) noexcept;
  void update(double d_meas, double sigma, const DimensionModel& m) noexcept;
  // A measurement that is a lower bound (the object is at least d_meas, its
  // far end hidden): the evidence "not as large as d_j" of the cells below
  // d_meas - 2σ is contradicted and cleared (log-odds raised to 0) before the
  // update, so a side coming into view grows with its measurement instead of
  // lagging the forgetting factor's ~8 frames behind.
  void update_lower_bound(double d_meas, double sigma, const DimensionModel& m) noexcept;
  // Density-weighted mean and standard deviation [m] (finite differences of the cumulative).
  double mean() const noexcept { return mean_; }
  double stddev() const noexcept { return std_; }
  std::size_t cells() const noexcept { return n_; }
  // Swaps the grids of two dimensions (a 90 degree heading correction swaps l and w).
  void swap(DimensionGrid& o) noexcept;

 private:
  void estimate() noexcept;
  std::array<float, kMaxCells> log_odds_{};
  std::size_t n_ = 0;
  double cell_ = 0.1;
  double mean_ = 0.0, std_ = 0.0;
};

}  // namespace rt
