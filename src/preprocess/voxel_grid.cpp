#include "preprocess/voxel_grid.hpp"

#include <algorithm>
#include <cmath>

namespace rt {

void VoxelGrid::reserve(std::size_t max_points) {
  // Load factor <= 0.5 keeps linear probing short.
  std::size_t cap = 16;
  while (cap < 2 * max_points) cap <<= 1;
  keys_.assign(cap, 0);
  slots_.assign(cap, 0);
  mask_ = cap - 1;
  used_.clear();
  used_.reserve(max_points);
  acc_.clear();
  acc_.reserve(max_points);
}

void VoxelGrid::filter(const PointCloud& in, const std::vector<std::uint32_t>& idx, double leaf,
                       PointCloud& out) noexcept {
  dropped_ = 0;
  acc_.clear();
  used_.clear();
  if (keys_.empty()) return;
  const double inv = 1.0 / leaf;
  const std::size_t cap_acc = acc_.capacity();
  // Probe only as much of the table as this call needs (load <= 0.5): a
  // small frame then stays in cache instead of hashing over the table
  // reserved for the largest frame. Slots beyond it are empty (cleared below).
  std::size_t cap = 16;
  while (cap < 2 * idx.size() && cap <= mask_) cap <<= 1;
  const std::size_t mask = std::min(cap - 1, mask_);
  for (const std::uint32_t p : idx) {
    const double px = in.x[p], py = in.y[p], pz = in.z[p];
    const std::uint64_t key =
        pack_cell(static_cast<std::int64_t>(std::floor(px * inv)), static_cast<std::int64_t>(std::floor(py * inv)),
                  static_cast<std::int64_t>(std::floor(pz * inv))) + 1U;
    std::size_t s = hash_cell(key) & mask;
    while (keys_[s] != 0 && keys_[s] != key) s = (s + 1) & mask;
    if (keys_[s] == 0) {
      if (acc_.size() >= cap_acc) {  // more voxels than reserved: refuse, never allocate
        ++dropped_;
        continue;
      }
      keys_[s] = key;
      slots_[s] = static_cast<std::uint32_t>(acc_.size());
      used_.push_back(static_cast<std::uint32_t>(s));
      acc_.push_back({0.0, 0.0, 0.0, 0.0, 0, 0, in.ring[p]});
    }
    Acc& a = acc_[slots_[s]];
    a.x += px;
    a.y += py;
    a.z += pz;
    a.i += in.intensity[p];
    a.t += in.t_offset_ns[p];
    ++a.n;
  }
  for (const Acc& a : acc_) {
    const double n = a.n;
    if (out.size() >= out.capacity()) {
      ++dropped_;
      continue;
    }
    out.push_back(static_cast<float>(a.x / n), static_cast<float>(a.y / n), static_cast<float>(a.z / n),
                  static_cast<float>(a.i / n), a.ring, static_cast<std::uint32_t>(a.t / a.n));
  }
  for (const std::uint32_t s : used_) keys_[s] = 0;
}

}  // namespace rt
