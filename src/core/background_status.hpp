// What the diagnostics carry about the learned static background
// (preprocess/background_model.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace rt {

// learning: for less than twice learn_s; ready: learned longer (a loaded model
// counts from when it began); stale: no frame for stale_s.
enum class BackgroundState : std::uint8_t { kOff = 0, kLearning, kReady, kStale };

inline const char* background_state_name(BackgroundState s) noexcept {
  switch (s) {
    case BackgroundState::kOff: return "off";
    case BackgroundState::kLearning: return "learning";
    case BackgroundState::kReady: return "ready";
    case BackgroundState::kStale: return "stale";
  }
  return "unknown";
}

struct BackgroundStatus {
  BackgroundState state = BackgroundState::kOff;
  double age_s = 0.0;            // since the model began learning (kept across restarts) [s]
  double share = 0.0;            // of the last frame's returns above the ground: background
  double learned_share = 0.0;    // of the last frame's returns above the ground: in learned cells
  std::size_t memory_bytes = 0;  // the model's tables
};

}  // namespace rt
