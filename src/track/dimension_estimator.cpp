#include "track/dimension_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace rt {

double inverse_sensor_model(double d_j, double d_meas, double sigma, double p_max, double p_min) noexcept {
  constexpr double kRef = 0.5;
  const double s = 1.0 / (1.0 + std::exp(-(d_j - d_meas) / std::max(sigma, 1e-6)));
  if (d_j <= d_meas) return p_max - 2.0 * (p_max - kRef) * s;  // P_max far below, 0.5 at d̃
  return 2.0 * kRef - p_min - 2.0 * (kRef - p_min) * s;        // 0.5 at d̃, P_min far above
}

void DimensionGrid::reset(const DimensionModel& m) noexcept {
  cell_ = m.cell;
  n_ = std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(m.d_max / m.cell)), 2, kMaxCells);
  log_odds_.fill(0.0F);  // P_ref = 0.5 everywhere
  estimate();
}

void DimensionGrid::update(double d_meas, double sigma, const DimensionModel& m) noexcept {
  if (!std::isfinite(d_meas) || d_meas < 0.0) return;
  // Beyond 8 σ from d̃ the model is flat (P_max below, P_min above to 3e-4):
  // its logit is a constant there, which saves the exp/log of most cells.
  const double band = 8.0 * std::max(sigma, 1e-6);
  const auto alpha = static_cast<float>(m.alpha);
  const auto lo_below = static_cast<float>(std::log(m.p_max / (1.0 - m.p_max)));
  const auto lo_above = static_cast<float>(std::log(m.p_min / (1.0 - m.p_min)));
  for (std::size_t j = 0; j < n_; ++j) {
    const double dj = (static_cast<double>(j) + 0.5) * cell_;
    float lo;
    if (dj < d_meas - band) {
      lo = lo_below;
    } else if (dj > d_meas + band) {
      lo = lo_above;
    } else {
      const double p = std::clamp(inverse_sensor_model(dj, d_meas, sigma, m.p_max, m.p_min), 1e-6, 1.0 - 1e-6);
      lo = static_cast<float>(std::log(p / (1.0 - p)));
    }
    log_odds_[j] = lo + alpha * log_odds_[j];
  }
  estimate();
}

void DimensionGrid::update_lower_bound(double d_meas, double sigma, const DimensionModel& m) noexcept {
  if (!std::isfinite(d_meas) || d_meas < 0.0) return;
  const double below = d_meas - 2.0 * std::max(sigma, 0.0);  // within 2σ of d̃ the model itself decides
  for (std::size_t j = 0; j < n_; ++j) {
    if ((static_cast<double>(j) + 0.5) * cell_ >= below) break;
    log_odds_[j] = std::max(log_odds_[j], 0.0F);
  }
  update(d_meas, sigma, m);
}

void DimensionGrid::estimate() noexcept {
  // P(d <= d_j) = 1 / (1 + exp(L_j)); the density is its finite difference,
  // the mass above the last cell is put on the last cell.
  double prev = 0.0, sum = 0.0, s1 = 0.0, s2 = 0.0;
  for (std::size_t j = 0; j < n_; ++j) {
    const double cdf = j + 1 == n_ ? 1.0 : 1.0 / (1.0 + static_cast<double>(std::exp(std::min(log_odds_[j], 80.0F))));
    const double p = std::max(0.0, cdf - prev);
    prev = std::max(prev, cdf);
    const double dj = (static_cast<double>(j) + 0.5) * cell_;
    sum += p;
    s1 += p * dj;
    s2 += p * dj * dj;
  }
  if (sum <= 0.0) return;
  mean_ = s1 / sum;
  std_ = std::sqrt(std::max(0.0, s2 / sum - mean_ * mean_));
}

void DimensionGrid::swap(DimensionGrid& o) noexcept {
  // Each grid keeps its own range. The one that grows knew nothing beyond
  // its old end but "at least that large": its new cells say "not larger"
  // (P(d <= d_j) = 1, the old last cell's mass stays at the end), so a width
  // held at its 5 m cap becomes a 5 m length, not one of 20 m (extending
  // with the last cell's value put all of that mass on the new end).
  std::swap(log_odds_, o.log_odds_);
  std::swap(mean_, o.mean_);
  std::swap(std_, o.std_);
  auto fix = [](DimensionGrid& g, std::size_t old_n) {
    constexpr float kNotLarger = -20.0F;  // logit of 1 - 2e-9
    for (std::size_t j = old_n; j < g.n_; ++j) g.log_odds_[j] = kNotLarger;
    g.estimate();
  };
  fix(*this, o.n_);
  fix(o, n_);
}

}  // namespace rt
