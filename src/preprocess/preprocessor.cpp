#include "preprocess/preprocessor.hpp"

#include <cmath>

namespace rt {

// PLACEHOLDER (skeleton): passes points through with the height shift only.
// The observer work replaces this with the full chain.
Preprocessor::Preprocessor(const MountingConfig& mounting, const PreprocessConfig& config)
    : mounting_(mounting), config_(config) {}

void Preprocessor::reconfigure(const MountingConfig& mounting, const PreprocessConfig& config) {
  mounting_ = mounting;
  config_ = config;
}

void Preprocessor::process(const PointCloud& in, PointCloud& out, PreprocessStats& stats) noexcept {
  out.clear();
  stats = {};
  stats.input = static_cast<std::uint32_t>(in.size());
  for (std::size_t i = 0; i < in.size() && i < out.capacity(); ++i) {
    out.push_back(in.x[i], in.y[i], in.z[i] + static_cast<float>(mounting_.height));
  }
  stats.after_voxel = static_cast<std::uint32_t>(out.size());
}

}  // namespace rt
