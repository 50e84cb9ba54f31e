#include "detect/euclidean_clusterer.hpp"

#include <algorithm>
#include <cmath>

#include "preprocess/voxel_grid.hpp"  // pack_cell, hash_cell, floor_to_int (header-only helpers)

namespace rt {

void EuclideanClusterer::reserve(std::size_t max_points) {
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
  cell_box_.reserve(max_points);
  coarse_key_.reserve(max_points);
}

std::uint32_t EuclideanClusterer::find(std::uint32_t i) noexcept {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

std::int32_t EuclideanClusterer::lookup(std::uint64_t key) const noexcept {
  std::size_t s = hash_cell(key) & mask_;
  while (table_[s].key != 0) {
    if (table_[s].key == key) return table_[s].cell;
    s = (s + 1) & mask_;
  }
  return -1;
}

namespace {

constexpr float kEdge = 1.0e5F;  // [cells] a non-finite or absurd coordinate is clamped to the edge of the grid
// Cells whose indices are within +-kSafe: the cell and distance arithmetic of
// their points is exact to far better than the 1 % margin of the cell edge,
// so two points of one such cell always pass the distance test.
constexpr std::int32_t kSafe = 4095;

std::int32_t cell_index(float v, float inv) noexcept {
  const float c = v * inv;
  return static_cast<std::int32_t>(floor_to_int(c > -kEdge && c < kEdge ? c : kEdge));
}

bool safe_cell(std::int32_t ix, std::int32_t iy, std::int32_t iz) noexcept {
  return ix > -kSafe && ix < kSafe && iy > -kSafe && iy < kSafe && iz > -kSafe && iz < kSafe;
}

}  // namespace

void EuclideanClusterer::cluster(const PointCloud& pts, double tolerance, std::uint32_t min_points, float z_weight) noexcept {
  clusters_.clear();
  order_.clear();
  used_.clear();
  cell_key_.clear();
  cell_ix_.clear();
  cell_iy_.clear();
  cell_iz_.clear();
  cell_box_.clear();
  point_cell_.clear();
  coarse_key_.clear();
  dropped_ = 0;
  if (table_.empty()) return;
  std::size_t n = pts.size();
  if (n > cap_) {
    dropped_ = n - cap_;
    n = cap_;
  }
  const float* px = pts.x.data();
  const float* py = pts.y.data();
  const float* pz = pts.z.data();
  const bool bev = z_weight == 0.0F;
  // With a z weight other than 0 and 1 the two ways of weighting a height
  // difference, (z_j - z_i) w and z_j w - z_i w, can differ in the last bit:
  // pairs within one cell of edge `tolerance` are tested the second way, the
  // others the first (the definition the grid of that edge had).
  const bool general_w = !(z_weight == 0.0F || z_weight == 1.0F);
  const auto inv_coarse = static_cast<float>(1.0 / tolerance);
  const double edge = 0.99 * tolerance / std::sqrt(bev ? 2.0 : 3.0);
  const auto inv_f = static_cast<float>(1.0 / edge);
  // The table in use this call: the smallest power of two >= 2n within the
  // reserved one (a small table stays in cache; only touched slots are cleared).
  mask_ = 15;
  while (mask_ + 1 < 2 * n && mask_ + 1 < table_.size()) mask_ = 2 * mask_ + 1;
  // 1. Hash every point into its cell; the cells' bounding boxes.
  for (std::size_t i = 0; i < n; ++i) {
    const float x = px[i], y = py[i], zw = pz[i] * z_weight;
    const auto ix = cell_index(x, inv_f);
    const auto iy = cell_index(y, inv_f);
    const auto iz = cell_index(zw, inv_f);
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
      cell_box_.push_back({x, x, y, y, zw, zw});
    } else {
      CellBox& b = cell_box_[static_cast<std::size_t>(table_[s].cell)];
      b.x0 = std::min(b.x0, x);
      b.x1 = std::max(b.x1, x);
      b.y0 = std::min(b.y0, y);
      b.y1 = std::max(b.y1, y);
      b.z0 = std::min(b.z0, zw);
      b.z1 = std::max(b.z1, zw);
    }
    point_cell_.push_back(static_cast<std::uint32_t>(table_[s].cell));
    if (general_w) {
      coarse_key_.push_back(pack_cell(cell_index(x, inv_coarse), cell_index(y, inv_coarse), cell_index(zw, inv_coarse)));
    }
  }
  const std::size_t ncells = cell_key_.size();
  // 2. Counting sort of the points by cell (ascending point index within a cell).
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[point_cell_[i] + 1];
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_pts_.resize(n);
  count_.assign(ncells, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = point_cell_[i];
    cell_pts_[cell_start_[c] + count_[c]++] = static_cast<std::uint32_t>(i);
  }
  // 3. Union-find. The distance test of a pair (NaN never passes).
  const float tol2 = static_cast<float>(tolerance * tolerance);
  auto close = [&](std::uint32_t i, std::uint32_t j) noexcept {
    const float ddx = px[j] - px[i], ddy = py[j] - py[i];
    const float ddz =
        general_w && coarse_key_[i] == coarse_key_[j] ? pz[j] * z_weight - pz[i] * z_weight : (pz[j] - pz[i]) * z_weight;
    return ddx * ddx + ddy * ddy + ddz * ddz <= tol2;
  };
  auto unite = [&](std::uint32_t i, std::uint32_t j) noexcept {
    const std::uint32_t ri = find(i), rj = find(j);
    if (ri != rj) parent_[std::max(ri, rj)] = std::min(ri, rj);  // root = smallest index
  };
  // A safe cell is one component: its points hang off its first (smallest) point.
  // Points of other cells are linked by the test, every pair.
  parent_.resize(n);
  for (std::size_t c = 0; c < ncells; ++c) {
    const std::uint32_t b0 = cell_start_[c], b1 = cell_start_[c + 1];
    const std::uint32_t first = cell_pts_[b0];
    if (safe_cell(cell_ix_[c], cell_iy_[c], cell_iz_[c])) {
      for (std::uint32_t a = b0; a < b1; ++a) parent_[cell_pts_[a]] = first;
      continue;
    }
    for (std::uint32_t a = b0; a < b1; ++a) parent_[cell_pts_[a]] = cell_pts_[a];
    for (std::uint32_t a = b0; a < b1; ++a) {
      for (std::uint32_t b = a + 1; b < b1; ++b) {
        if (close(cell_pts_[a], cell_pts_[b])) unite(cell_pts_[a], cell_pts_[b]);
      }
    }
  }
  // Each unordered pair of neighbouring cells once: the forward half of the
  // offsets within +-2 cells (2 edges > the tolerance), in the plane for BEV.
  int offsets[62][3];
  int noff = 0;
  for (int dx = -2; dx <= 2; ++dx) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dz = bev ? 0 : -2; dz <= (bev ? 0 : 2); ++dz) {
        const bool forward = dx > 0 || (dx == 0 && (dy > 0 || (dy == 0 && dz > 0)));
        if (!forward) continue;
        offsets[noff][0] = dx;
        offsets[noff][1] = dy;
        offsets[noff][2] = dz;
        ++noff;
      }
    }
  }
  for (std::size_t c = 0; c < ncells; ++c) {
    const bool safe_c = safe_cell(cell_ix_[c], cell_iy_[c], cell_iz_[c]);
    const CellBox& bc = cell_box_[c];
    for (int o = 0; o < noff; ++o) {
      const std::int32_t jx = cell_ix_[c] + offsets[o][0], jy = cell_iy_[c] + offsets[o][1], jz = cell_iz_[c] + offsets[o][2];
      const std::int32_t nc = lookup(pack_cell(jx, jy, jz) + 1U);
      if (nc < 0) continue;
      const auto ncu = static_cast<std::size_t>(nc);
      const std::uint32_t a0 = cell_start_[c], a1 = cell_start_[c + 1];
      const std::uint32_t b0 = cell_start_[ncu], b1 = cell_start_[ncu + 1];
      if (safe_c && safe_cell(jx, jy, jz)) {
        // Bounding boxes too far apart: no pair passes. Exact: float
        // subtraction, products and sums are monotone, so the gap computed
        // like a pair's distance bounds every pair's from below (the z gap
        // only when the weighting is the same for every pair).
        const CellBox& bn = cell_box_[ncu];
        const float gx = std::max(0.0F, std::max(bn.x0 - bc.x1, bc.x0 - bn.x1));
        const float gy = std::max(0.0F, std::max(bn.y0 - bc.y1, bc.y0 - bn.y1));
        const float gz = general_w ? 0.0F : std::max(0.0F, std::max(bn.z0 - bc.z1, bc.z0 - bn.z1));
        if (!(gx * gx + gy * gy + gz * gz <= tol2)) continue;
        // Two components: the first pair within the tolerance joins them.
        if (find(cell_pts_[a0]) == find(cell_pts_[b0])) continue;
        bool linked = false;
        for (std::uint32_t a = a0; a < a1 && !linked; ++a) {
          for (std::uint32_t b = b0; b < b1; ++b) {
            if (close(cell_pts_[a], cell_pts_[b])) {
              unite(cell_pts_[a], cell_pts_[b]);
              linked = true;
              break;
            }
          }
        }
        continue;
      }
      for (std::uint32_t a = a0; a < a1; ++a) {
        for (std::uint32_t b = b0; b < b1; ++b) {
          if (close(cell_pts_[a], cell_pts_[b])) unite(cell_pts_[a], cell_pts_[b]);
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

}  // namespace rt
