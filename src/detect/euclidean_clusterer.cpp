#include "detect/euclidean_clusterer.hpp"

#include <algorithm>
#include <cmath>

#include "preprocess/voxel_grid.hpp"  // pack_cell, hash_cell (header-only helpers)

namespace rt {

void EuclideanClusterer::reserve(std::size_t max_points) {
  cap_ = max_points;
  std::size_t cap = 16;
  while (cap < 2 * max_points) cap <<= 1;
  keys_.assign(cap, 0);
  cell_id_.assign(cap, -1);
  mask_ = cap - 1;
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
}

std::uint32_t EuclideanClusterer::find(std::uint32_t i) noexcept {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

std::int32_t EuclideanClusterer::lookup(std::uint64_t key) const noexcept {
  std::size_t s = hash_cell(key) & probe_mask_;
  while (keys_[s] != 0) {
    if (keys_[s] == key) return cell_id_[s];
    s = (s + 1) & probe_mask_;
  }
  return -1;
}

void EuclideanClusterer::cluster(const PointCloud& pts, double tolerance, std::uint32_t min_points) noexcept {
  clusters_.clear();
  order_.clear();
  used_.clear();
  cell_key_.clear();
  cell_ix_.clear();
  cell_iy_.clear();
  cell_iz_.clear();
  point_cell_.clear();
  dropped_ = 0;
  if (keys_.empty()) return;
  std::size_t n = pts.size();
  if (n > cap_) {
    dropped_ = n - cap_;
    n = cap_;
  }
  // Probe only as much of the table as this call needs (load <= 0.5): the
  // 27-cell lookups of a small frame then stay in cache instead of hashing
  // over the table reserved for the largest frame. Slots beyond are empty.
  std::size_t table = 16;
  while (table < 2 * n && table <= mask_) table <<= 1;
  probe_mask_ = std::min(table - 1, mask_);
  const double inv = 1.0 / tolerance;
  // 1. Hash every point into its cell.
  for (std::size_t i = 0; i < n; ++i) {
    const auto ix = static_cast<std::int32_t>(std::floor(pts.x[i] * inv));
    const auto iy = static_cast<std::int32_t>(std::floor(pts.y[i] * inv));
    const auto iz = static_cast<std::int32_t>(std::floor(pts.z[i] * inv));
    const std::uint64_t key = pack_cell(ix, iy, iz) + 1U;
    std::size_t s = hash_cell(key) & probe_mask_;
    while (keys_[s] != 0 && keys_[s] != key) s = (s + 1) & probe_mask_;
    if (keys_[s] == 0) {
      keys_[s] = key;
      cell_id_[s] = static_cast<std::int32_t>(cell_key_.size());
      used_.push_back(static_cast<std::uint32_t>(s));
      cell_key_.push_back(key);
      cell_ix_.push_back(ix);
      cell_iy_.push_back(iy);
      cell_iz_.push_back(iz);
    }
    point_cell_.push_back(static_cast<std::uint32_t>(cell_id_[s]));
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
  // 3. Union-find over candidate pairs in the cell and its 26 neighbours; each
  //    unordered cell pair is visited once (neighbour id >= own id).
  parent_.resize(n);
  for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  const float tol2 = static_cast<float>(tolerance * tolerance);
  for (std::size_t c = 0; c < ncells; ++c) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const std::int32_t nc = lookup(pack_cell(cell_ix_[c] + dx, cell_iy_[c] + dy, cell_iz_[c] + dz) + 1U);
          if (nc < 0 || static_cast<std::size_t>(nc) < c) continue;
          const bool same = static_cast<std::size_t>(nc) == c;
          for (std::uint32_t a = cell_start_[c]; a < cell_start_[c + 1]; ++a) {
            const std::uint32_t i = cell_pts_[a];
            const float xi = pts.x[i], yi = pts.y[i], zi = pts.z[i];
            for (std::uint32_t b = same ? a + 1 : cell_start_[nc]; b < cell_start_[nc + 1]; ++b) {
              const std::uint32_t j = cell_pts_[b];
              const float ddx = pts.x[j] - xi, ddy = pts.y[j] - yi, ddz = pts.z[j] - zi;
              if (ddx * ddx + ddy * ddy + ddz * ddz > tol2) continue;
              const std::uint32_t ri = find(i), rj = find(j);
              if (ri != rj) parent_[std::max(ri, rj)] = std::min(ri, rj);  // root = smallest index
            }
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
  for (const std::uint32_t s : used_) {
    keys_[s] = 0;
    cell_id_[s] = -1;
  }
}

}  // namespace rt
