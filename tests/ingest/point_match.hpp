// Point-set comparison for decoder checks against reference clouds: the
// fraction of points of A that have a point of B within a radius.
#pragma once

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/point_cloud.hpp"

namespace rt::test {

// mask[i]: point i of A has a point of B within `radius`.
inline std::vector<bool> matched_mask(const PointCloud& a, const PointCloud& b, float radius) {
  std::vector<bool> mask(a.size(), false);
  auto key = [](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i & 0x1FFFFF) | ((j & 0x1FFFFF) << 21) | ((k & 0x1FFFFF) << 42);
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  grid.reserve(b.size());
  auto cell = [&](float v) { return static_cast<std::int64_t>(std::floor(v / radius)); };
  for (std::size_t n = 0; n < b.size(); ++n)
    grid[key(cell(b.x[n]), cell(b.y[n]), cell(b.z[n]))].push_back(static_cast<std::uint32_t>(n));
  const float r2 = radius * radius;
  for (std::size_t n = 0; n < a.size(); ++n) {
    const auto ci = cell(a.x[n]), cj = cell(a.y[n]), ck = cell(a.z[n]);
    bool found = false;
    for (int di = -1; di <= 1 && !found; ++di)
      for (int dj = -1; dj <= 1 && !found; ++dj)
        for (int dk = -1; dk <= 1 && !found; ++dk) {
          const auto it = grid.find(key(ci + di, cj + dj, ck + dk));
          if (it == grid.end()) continue;
          for (auto m : it->second) {
            const float dx = a.x[n] - b.x[m], dy = a.y[n] - b.y[m], dz = a.z[n] - b.z[m];
            if (dx * dx + dy * dy + dz * dz <= r2) {
              found = true;
              break;
            }
          }
        }
    mask[n] = found;
  }
  return mask;
}

inline double fraction_matched(const PointCloud& a, const PointCloud& b, float radius) {
  if (a.empty()) return 0.0;
  const auto mask = matched_mask(a, b, radius);
  std::size_t hit = 0;
  for (bool m : mask) hit += m;
  return static_cast<double>(hit) / static_cast<double>(a.size());
}

// The points of `p` whose azimuth about z (atan2(y, x)) is more than
// `half_width_deg` away from `center_deg`.
inline PointCloud outside_azimuth_band(const PointCloud& p, double center_deg, double half_width_deg) {
  PointCloud out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double d = std::atan2(p.y[i], p.x[i]) * 180.0 / 3.14159265358979323846 - center_deg;
    d = std::remainder(d, 360.0);
    if (std::abs(d) > half_width_deg) out.push_back(p.x[i], p.y[i], p.z[i]);
  }
  return out;
}

}  // namespace rt::test
