// Latency of the most recent frames: last, mean and p99 over a fixed window.
// Written and read by one thread (the tracking stage); no allocation after
// construction.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

#include "core/diagnostics.hpp"

namespace rt {

class LatencyWindow {
 public:
  static constexpr std::size_t kSize = 512;  // ~51 s of frames at 10 Hz

  void add(double ms) noexcept {
    values_[next_ % kSize] = ms;
    ++next_;
    last_ = ms;
  }

  std::size_t count() const noexcept { return std::min(next_, kSize); }

  LatencySummary summary() noexcept {
    LatencySummary s;
    const std::size_t n = count();
    if (n == 0) return s;
    s.last_ms = last_;
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      sum += values_[i];
      scratch_[i] = values_[i];
    }
    s.mean_ms = sum / static_cast<double>(n);
    const std::size_t k = (n * 99 + 99) / 100 - 1;  // nearest-rank p99
    std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(k),
                     scratch_.begin() + static_cast<std::ptrdiff_t>(n));
    s.p99_ms = scratch_[k];
    return s;
  }

 private:
  std::array<double, kSize> values_{};
  std::array<double, kSize> scratch_{};
  std::size_t next_ = 0;
  double last_ = 0.0;
};

}  // namespace rt
