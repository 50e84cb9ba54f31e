#include "track/existence.hpp"

#include <algorithm>
#include <cmath>

#include "core/portable_math.hpp"

namespace rt {

void TrackHistory::push(const HistorySample& s) noexcept {
  buf_[head_] = s;
  head_ = (head_ + 1) % kCapacity;
  size_ = std::min(size_ + 1, kCapacity);
}

namespace {
// 1 - σ / t over the samples that `use` selects; 0.5 with fewer than 3 of them.
template <class Value, class Use>
double stability(const TrackHistory& h, std::size_t n, double t, Value value, Use use) noexcept {
  double sum = 0.0;
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use(h.at(i))) continue;
    sum += value(h.at(i));
    ++m;
  }
  if (m < 3) return 0.5;
  const double mean = sum / static_cast<double>(m);
  double var = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use(h.at(i))) continue;
    const double d = value(h.at(i)) - mean;
    var += d * d;
  }
  return 1.0 - std::sqrt(var / static_cast<double>(m)) / t;
}
}  // namespace

ExistenceFactors existence(const TrackingConfig& cfg, std::size_t age_frames, const TrackHistory& h) noexcept {
  ExistenceFactors out;
  const std::size_t n = std::min<std::size_t>(h.size(), static_cast<std::size_t>(std::max(2, cfg.history_frames)));
  out.f[0] = 1.0 / (1.0 + std::exp(-cfg.k_age * (static_cast<double>(age_frames) - cfg.n_offset)));
  std::size_t assoc = 0;
  for (std::size_t i = 0; i < n; ++i) assoc += h.at(i).associated ? 1U : 0U;
  // f_A: the association rate, squared (the project's choice). The paper's
  // constants leave the stability factors of slow clutter around 0.6, so a
  // linear rate cannot hold a track seen in 1 frame of 3 below 0.35 with any
  // weights; the square keeps a steady track at 1 and makes intermittent
  // detection the decisive evidence (1/3 -> 0.11, 0.8 -> 0.64).
  // Over at least existence_min_frames (capped by the history window): the
  // frames before the track's birth had no association.
  const auto min_frames = static_cast<std::size_t>(std::clamp(cfg.existence_min_frames, 1, std::max(2, cfg.history_frames)));
  const std::size_t window = std::max(n, min_frames);
  const double rate = static_cast<double>(assoc) / static_cast<double>(window);
  out.f[1] = rate * rate;
  const auto measured = [](const HistorySample& s) { return s.associated; };
  out.f[2] = stability(
      h, n, cfg.t_aspect, [](const HistorySample& s) { return s.aspect; }, measured);
  out.f[3] = stability(
      h, n, cfg.t_volume, [](const HistorySample& s) { return s.volume; }, measured);
  out.f[4] = stability(
      h, n, cfg.t_velocity, [](const HistorySample& s) { return rt::norm2d(s.vx, s.vy); }, measured);
  out.f[5] = stability(
      h, n, cfg.t_yaw_rate, [](const HistorySample& s) { return s.yaw_rate; }, measured);
  double p = 0.0, wsum = 0.0;
  for (std::size_t k = 0; k < 6; ++k) {
    out.f[k] = std::clamp(out.f[k], 0.0, 1.0);
    p += cfg.existence_weights[k] * out.f[k];
    wsum += cfg.existence_weights[k];
  }
  out.p = wsum > 0.0 ? std::clamp(p / wsum, 0.0, 1.0) : 0.0;
  return out;
}

double detection_evidence(const TrackingConfig& cfg, std::uint32_t num_points, double size_fit) noexcept {
  const double lo = cfg.evidence_min_points, hi = std::max<double>(cfg.evidence_full_points, lo + 1.0);
  const double returns = std::clamp((static_cast<double>(num_points) - lo) / (hi - lo), 0.0, 1.0);
  return cfg.evidence_gain * returns * std::clamp(size_fit, 0.0, 1.0);
}

double logit(double p) noexcept {
  const double q = std::clamp(p, 1e-9, 1.0 - 1e-9);
  return std::log(q / (1.0 - q));
}

double logistic(double l) noexcept { return 1.0 / (1.0 + std::exp(-l)); }

}  // namespace rt
