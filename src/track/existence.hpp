// Existence probability (paper, section "Existence probability estimation"):
// p_e = Σ w_j f_j over f_N (age), f_A (association rate), f_AR (aspect ratio
// stability), f_V (volume stability), f_v (speed stability), f_ω (yaw rate
// stability); each factor is clamped to [0, 1].
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "track/tracking_config.hpp"

namespace rt {

// One frame of a track's history.
struct HistorySample {
  double t = 0.0;  // [s] since the tracker's first frame
  bool associated = false;
  double aspect = 0.0;        // l / w of the measured box (when associated)
  double volume = 0.0;        // [m^3] of the measured box (when associated)
  double vx = 0.0, vy = 0.0;  // [m/s]
  double yaw_rate = 0.0;      // [rad/s]
};

// A fixed-capacity ring of the newest samples.
class TrackHistory {
 public:
  static constexpr std::size_t kCapacity = 64;
  void clear() noexcept {
    size_ = 0;
    head_ = 0;
  }
  void push(const HistorySample& s) noexcept;
  std::size_t size() const noexcept { return size_; }
  // i = 0 is the newest sample.
  const HistorySample& at(std::size_t i) const noexcept { return buf_[(head_ + kCapacity - 1 - i) % kCapacity]; }

 private:
  std::array<HistorySample, kCapacity> buf_{};
  std::size_t size_ = 0, head_ = 0;
};

struct ExistenceFactors {
  std::array<double, 6> f{};  // f_N f_A f_AR f_V f_v f_ω
  double p = 0.0;
};

// `age_frames` = N; the factors use the newest cfg.history_frames samples.
// The four stability factors are taken over the associated samples only: the
// measured box (a box that jumps from frame to frame marks vegetation and
// noise) and the state right after its update. Frames without a detection
// would only repeat the prediction and fake a stable motion. With fewer than 3 samples a
// standard deviation means nothing: such a factor is 0.5 (undecided).
ExistenceFactors existence(const TrackingConfig& cfg, std::size_t age_frames, const TrackHistory& h) noexcept;

// Existence from evidence (TrackingConfig::evidence_existence): the log-odds
// one detection adds, from its returns and `size_fit`, the probability that
// its box is a road user's by its size (1 - P(other | l, w, h)).
double detection_evidence(const TrackingConfig& cfg, std::uint32_t num_points, double size_fit) noexcept;
// Log-odds and probability.
double logit(double p) noexcept;
double logistic(double l) noexcept;

}  // namespace rt
