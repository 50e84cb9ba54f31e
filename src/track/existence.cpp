#include "track/existence.hpp"

#include <algorithm>
#include <cmath>

namespace rt {

void TrackHistory::push(const HistorySample& s) noexcept {
  buf_[head_] = s;
  head_ = (head_ + 1) % kCapacity;
  size_ = std::min(size_ + 1, kCapacity);
}

ExistenceFactors existence(const TrackingConfig& cfg, std::size_t age_frames, const TrackHistory& h) noexcept {
  ExistenceFactors out;
  const std::size_t n = std::min<std::size_t>(h.size(), static_cast<std::size_t>(std::max(2, cfg.history_frames)));
  out.f[0] = 1.0 / (1.0 + std::exp(-cfg.k_age * (static_cast<double>(age_frames) - cfg.n_offset)));
  std::size_t assoc = 0;
  // Welford-free two-pass statistics over at most 64 samples.
  double m[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const HistorySample& s = h.at(i);
    assoc += s.associated ? 1U : 0U;
    m[0] += s.aspect;
    m[1] += s.volume;
    m[2] += std::hypot(s.vx, s.vy);
    m[3] += s.yaw_rate;
  }
  out.f[1] = n > 0 ? static_cast<double>(assoc) / static_cast<double>(n) : 0.0;
  if (n < 3) {
    out.f[2] = out.f[3] = out.f[4] = out.f[5] = 0.5;
  } else {
    for (double& v : m) v /= static_cast<double>(n);
    double var[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      const HistorySample& s = h.at(i);
      const double x[4] = {s.aspect, s.volume, std::hypot(s.vx, s.vy), s.yaw_rate};
      for (int k = 0; k < 4; ++k) var[k] += (x[k] - m[k]) * (x[k] - m[k]);
    }
    const double t[4] = {cfg.t_aspect, cfg.t_volume, cfg.t_velocity, cfg.t_yaw_rate};
    for (int k = 0; k < 4; ++k) {
      const double sd = std::sqrt(var[k] / static_cast<double>(n));
      out.f[static_cast<std::size_t>(2 + k)] = 1.0 - sd / t[k];
    }
  }
  double p = 0.0, wsum = 0.0;
  for (std::size_t k = 0; k < 6; ++k) {
    out.f[k] = std::clamp(out.f[k], 0.0, 1.0);
    p += cfg.existence_weights[k] * out.f[k];
    wsum += cfg.existence_weights[k];
  }
  out.p = wsum > 0.0 ? std::clamp(p / wsum, 0.0, 1.0) : 0.0;
  return out;
}

}  // namespace rt
