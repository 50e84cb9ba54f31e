#include "preprocess/voxel_grid.hpp"

#include <cmath>

namespace rt {

void VoxelGrid::reserve(std::size_t max_points) {
  // Load factor <= 0.5 keeps linear probing short.
  std::size_t cap = 16;
  while (cap < 2 * max_points) cap <<= 1;
  table_.assign(cap, Slot{0, 0});
  mask_ = 15;
  used_.clear();
  used_.reserve(max_points);
  acc_.clear();
  acc_.reserve(max_points);
}

void VoxelGrid::begin(double leaf, std::size_t n_hint) noexcept {
  dropped_ = 0;
  acc_.clear();
  used_.clear();
  inv_leaf_ = 1.0 / leaf;
  // The table in use this call: the smallest power of two >= 2n within the
  // reserved one (a small table stays in cache; only touched slots are cleared).
  mask_ = 15;
  while (mask_ + 1 < 2 * n_hint && mask_ + 1 < table_.size()) mask_ = 2 * mask_ + 1;
  last_key_ = 0;
}

void VoxelGrid::add(float x, float y, float z, float intensity, std::uint16_t ring, std::uint32_t t_ns) noexcept {
  if (table_.empty()) return;
  const auto inv = static_cast<float>(inv_leaf_);
  const std::uint64_t key =
      pack_cell(static_cast<std::int64_t>(std::floor(x * inv)), static_cast<std::int64_t>(std::floor(y * inv)),
                static_cast<std::int64_t>(std::floor(z * inv))) + 1U;
  std::uint32_t slot_acc = last_acc_;
  if (key != last_key_) {
    std::size_t s = hash_cell(key) & mask_;
    while (table_[s].key != 0 && table_[s].key != key) s = (s + 1) & mask_;
    if (table_[s].key == 0) {
      if (acc_.size() >= acc_.capacity() || 2 * acc_.size() > mask_) {  // full: refuse, never allocate
        ++dropped_;
        return;
      }
      table_[s] = {key, static_cast<std::uint32_t>(acc_.size())};
      used_.push_back(static_cast<std::uint32_t>(s));
      acc_.push_back({0.0, 0.0, 0.0, 0.0, 0, 0, ring});
    }
    slot_acc = table_[s].acc;
    last_key_ = key;
    last_acc_ = slot_acc;
  }
  Acc& a = acc_[slot_acc];
  a.x += x;
  a.y += y;
  a.z += z;
  a.i += intensity;
  a.t += t_ns;
  ++a.n;
}

void VoxelGrid::finish(PointCloud& out) noexcept {
  for (const Acc& a : acc_) {
    const double n = a.n;
    if (out.size() >= out.capacity()) {
      ++dropped_;
      continue;
    }
    out.push_back(static_cast<float>(a.x / n), static_cast<float>(a.y / n), static_cast<float>(a.z / n),
                  static_cast<float>(a.i / n), a.ring, static_cast<std::uint32_t>(a.t / a.n));
  }
  for (const std::uint32_t s : used_) table_[s].key = 0;
  used_.clear();
  last_key_ = 0;
}

void VoxelGrid::filter(const PointCloud& in, const std::vector<std::uint32_t>& idx, double leaf,
                       PointCloud& out) noexcept {
  begin(leaf, idx.size());
  for (const std::uint32_t p : idx) add(in.x[p], in.y[p], in.z[p], in.intensity[p], in.ring[p], in.t_offset_ns[p]);
  finish(out);
}

}  // namespace rt
