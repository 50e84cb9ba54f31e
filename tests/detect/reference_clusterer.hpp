// The Euclidean clusterer as it was before the cells of edge tol/sqrt(d)
// (commit bbd4047): cells of edge `tolerance`, every pair inside a cell
// tested. The reference whose clusters the new one must reproduce exactly
// (tests/detect/test_clustering.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/point_cloud.hpp"
#include "detect/euclidean_clusterer.hpp"
#include "preprocess/voxel_grid.hpp"

namespace rt::reference {

class ReferenceClusterer {
 public:
  void reserve(std::size_t max_points);
  // Clusters `pts`; clusters smaller than min_points are dropped. Points
  // beyond the reserved capacity are ignored (counted in dropped()).
  // `z_weight` scales the height difference in the distance: 1 = 3D
  // Euclidean, 0 = ground plane (BEV) distance, the points of a column of any
  // height are one cell.
  void cluster(const PointCloud& pts, double tolerance, std::uint32_t min_points, float z_weight = 1.0F) noexcept;

  const std::vector<ClusterRange>& clusters() const noexcept { return clusters_; }
  // Point indices grouped by cluster, in order of each cluster's first point.
  const std::vector<std::uint32_t>& indices() const noexcept { return order_; }
  std::size_t dropped() const noexcept { return dropped_; }

 private:
  std::uint32_t find(std::uint32_t i) noexcept;
  std::int32_t lookup(std::uint64_t key) const noexcept;

  struct Slot {
    std::uint64_t key;  // packed cell + 1, 0 = empty
    std::int32_t cell;  // cell index
  };
  std::vector<Slot> table_;              // key and value side by side: one cache miss per probe
  std::vector<std::uint32_t> used_;      // touched slots
  std::vector<std::uint64_t> cell_key_;  // per cell: its key
  std::vector<std::int32_t> cell_ix_, cell_iy_, cell_iz_;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_pts_;
  std::vector<std::uint32_t> point_cell_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> whole_;  // per cell: one component after the in-cell pass
  std::vector<std::int32_t> label_;
  std::vector<std::uint32_t> count_;
  std::vector<std::uint32_t> order_;
  std::vector<ClusterRange> clusters_;
  std::size_t mask_ = 0;  // of the part of the table in use this call
  std::size_t cap_ = 0;
  std::size_t dropped_ = 0;
};

inline void ReferenceClusterer::reserve(std::size_t max_points) {
  cap_ = max_points;
  std::size_t cap = 16;
  while (cap < 2 * max_points) cap <<= 1;
  table_.assign(cap, Slot{0, -1});
  mask_ = 15;
  used_.reserve(max_points);
  cell_key_.reserve(max_points);
  cell_ix_.reserve(max_points);
  cell_iy_.reserve(max_points);
  cell_iz_.reserve(max_points);
  cell_start_.reserve(max_points + 1);
  cell_pts_.reserve(max_points);
  point_cell_.reserve(max_points);
  parent_.reserve(max_points);
  label_.reserve(max_points);
  count_.reserve(max_points + 1);
  order_.reserve(max_points);
  clusters_.reserve(max_points);
  whole_.reserve(max_points);
}

inline std::uint32_t ReferenceClusterer::find(std::uint32_t i) noexcept {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

inline std::int32_t ReferenceClusterer::lookup(std::uint64_t key) const noexcept {
  std::size_t s = hash_cell(key) & mask_;
  while (table_[s].key != 0) {
    if (table_[s].key == key) return table_[s].cell;
    s = (s + 1) & mask_;
  }
  return -1;
}

inline void ReferenceClusterer::cluster(const PointCloud& pts, double tolerance, std::uint32_t min_points, float z_weight) noexcept {
  clusters_.clear();
  order_.clear();
  used_.clear();
  cell_key_.clear();
  cell_ix_.clear();
  cell_iy_.clear();
  cell_iz_.clear();
  point_cell_.clear();
  dropped_ = 0;
  if (table_.empty()) return;
  std::size_t n = pts.size();
  if (n > cap_) {
    dropped_ = n - cap_;
    n = cap_;
  }
  const double inv = 1.0 / tolerance;
  // The table in use this call: the smallest power of two >= 2n within the
  // reserved one (a small table stays in cache; only touched slots are cleared).
  mask_ = 15;
  while (mask_ + 1 < 2 * n && mask_ + 1 < table_.size()) mask_ = 2 * mask_ + 1;
  // 1. Hash every point into its cell.
  for (std::size_t i = 0; i < n; ++i) {
    // A non-finite or absurd coordinate gets a cell at the edge of the grid
    // (no overflow in the cast); the distance test below never links it.
    const auto inv_f = static_cast<float>(inv);
    auto cell_of = [inv_f](float v) noexcept {
      constexpr float kEdge = 1.0e5F;  // [cells]
      const float c = v * inv_f;
      return static_cast<std::int32_t>(floor_to_int(c > -kEdge && c < kEdge ? c : kEdge));
    };
    const auto ix = cell_of(pts.x[i]);
    const auto iy = cell_of(pts.y[i]);
    const auto iz = cell_of(pts.z[i] * z_weight);
    const std::uint64_t key = pack_cell(ix, iy, iz) + 1U;
    std::size_t s = hash_cell(key) & mask_;
    while (table_[s].key != 0 && table_[s].key != key) s = (s + 1) & mask_;
    if (table_[s].key == 0) {
      table_[s] = {key, static_cast<std::int32_t>(cell_key_.size())};
      used_.push_back(static_cast<std::uint32_t>(s));
      cell_key_.push_back(key);
      cell_ix_.push_back(ix);
      cell_iy_.push_back(iy);
      cell_iz_.push_back(iz);
    }
    point_cell_.push_back(static_cast<std::uint32_t>(table_[s].cell));
  }
  const std::size_t ncells = cell_key_.size();
  // 2. Counting sort of the points by cell.
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[point_cell_[i] + 1];
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_pts_.resize(n);
  count_.assign(ncells, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = point_cell_[i];
    cell_pts_[cell_start_[c] + count_[c]++] = static_cast<std::uint32_t>(i);
  }
  // 3. Union-find over candidate pairs. First inside each cell; then each
  //    unordered pair of neighbouring cells once, through the 13 offsets of
  //    the forward half of the 26-neighbourhood. When both cells came out of
  //    the first pass as one component each (the rule for a voxelised
  //    surface: 0.1 m voxels in a cell of the tolerance), the pair needs one
  //    link at most: it is skipped when they already share a root and left
  //    at the first link otherwise. That keeps the cost near linear.
  parent_.resize(n);
  for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  const float tol2 = static_cast<float>(tolerance * tolerance);
  auto link = [&](std::uint32_t i, std::uint32_t j) noexcept {
    const float ddx = pts.x[j] - pts.x[i], ddy = pts.y[j] - pts.y[i], ddz = (pts.z[j] - pts.z[i]) * z_weight;
    if (!(ddx * ddx + ddy * ddy + ddz * ddz <= tol2)) return false;  // NaN never links
    const std::uint32_t ri = find(i), rj = find(j);
    if (ri != rj) parent_[std::max(ri, rj)] = std::min(ri, rj);  // root = smallest index
    return true;
  };
  whole_.assign(ncells, 0);
  for (std::size_t c = 0; c < ncells; ++c) {
    for (std::uint32_t a = cell_start_[c]; a < cell_start_[c + 1]; ++a) {
      const std::uint32_t i = cell_pts_[a];
      const float xi = pts.x[i], yi = pts.y[i], zi = pts.z[i] * z_weight;
      std::uint32_t ri = find(i);
      for (std::uint32_t b = a + 1; b < cell_start_[c + 1]; ++b) {
        const std::uint32_t j = cell_pts_[b];
        const float ddx = pts.x[j] - xi, ddy = pts.y[j] - yi, ddz = pts.z[j] * z_weight - zi;
        if (!(ddx * ddx + ddy * ddy + ddz * ddz <= tol2)) continue;
        const std::uint32_t rj = find(j);
        if (rj == ri) continue;
        const std::uint32_t r = std::min(ri, rj);
        parent_[std::max(ri, rj)] = r;
        ri = r;
      }
    }
    const std::uint32_t r0 = find(cell_pts_[cell_start_[c]]);
    bool one = true;
    for (std::uint32_t a = cell_start_[c] + 1; a < cell_start_[c + 1] && one; ++a) one = find(cell_pts_[a]) == r0;
    whole_[c] = one ? 1 : 0;
  }
  static constexpr int kForward[13][3] = {{1, -1, -1}, {1, -1, 0}, {1, -1, 1}, {1, 0, -1}, {1, 0, 0}, {1, 0, 1}, {1, 1, -1},
                                          {1, 1, 0},   {1, 1, 1},  {0, 1, -1}, {0, 1, 0},  {0, 1, 1}, {0, 0, 1}};
  for (std::size_t c = 0; c < ncells; ++c) {
    for (const auto& o : kForward) {
      const std::int32_t nc = lookup(pack_cell(cell_ix_[c] + o[0], cell_iy_[c] + o[1], cell_iz_[c] + o[2]) + 1U);
      if (nc < 0) continue;
      const auto ncu = static_cast<std::size_t>(nc);
      const bool both_whole = whole_[c] != 0 && whole_[ncu] != 0;
      if (both_whole && find(cell_pts_[cell_start_[c]]) == find(cell_pts_[cell_start_[ncu]])) continue;
      bool linked = false;
      for (std::uint32_t a = cell_start_[c]; a < cell_start_[c + 1] && !(both_whole && linked); ++a) {
        for (std::uint32_t b = cell_start_[ncu]; b < cell_start_[ncu + 1]; ++b) {
          if (link(cell_pts_[a], cell_pts_[b]) && both_whole) {
            linked = true;
            break;
          }
        }
      }
    }
  }
  // 4. Labels in order of each component's smallest point index, sizes, filter.
  label_.assign(n, -1);
  count_.assign(n + 1, 0);
  std::int32_t nlabels = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = find(static_cast<std::uint32_t>(i));
    if (label_[r] < 0) label_[r] = nlabels++;
    ++count_[static_cast<std::size_t>(label_[r])];
  }
  // Offsets of the kept clusters; dropped ones get offset UINT32_MAX.
  std::uint32_t offset = 0;
  std::vector<std::uint32_t>& start = cell_start_;  // reused as per-label offsets
  start.assign(static_cast<std::size_t>(nlabels), 0);
  for (std::int32_t l = 0; l < nlabels; ++l) {
    const std::uint32_t sz = count_[static_cast<std::size_t>(l)];
    if (sz < min_points) {
      start[static_cast<std::size_t>(l)] = UINT32_MAX;
      continue;
    }
    start[static_cast<std::size_t>(l)] = offset;
    clusters_.push_back({offset, offset + sz});
    offset += sz;
  }
  order_.resize(offset);
  for (std::size_t i = 0; i < n; ++i) {
    const auto l = static_cast<std::size_t>(label_[find(static_cast<std::uint32_t>(i))]);
    if (start[l] == UINT32_MAX) continue;
    order_[start[l]++] = static_cast<std::uint32_t>(i);
  }
  for (const std::uint32_t s : used_) table_[s] = {0, -1};
}

}  // namespace rt::reference
