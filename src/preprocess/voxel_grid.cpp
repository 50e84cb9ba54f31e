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
  keys_.clear();
  keys_.reserve(max_points);
  last_voxels_ = 0;
}

void VoxelGrid::begin(double leaf, std::size_t n_hint) noexcept {
  dropped_ = 0;
  acc_.clear();
  used_.clear();
  inv_leaf_ = 1.0 / leaf;
  keys_.clear();
  // The largest table this call may use: the smallest power of two >= 2n
  // within the reserved one (at most half full for any n points).
  max_mask_ = 15;
  while (max_mask_ + 1 < 2 * n_hint && max_mask_ + 1 < table_.size()) max_mask_ = 2 * max_mask_ + 1;
  // The table it starts on: a quarter full with the previous call's voxels.
  mask_ = 1023;
  while (mask_ + 1 < 4 * last_voxels_ && mask_ < max_mask_) mask_ = 2 * mask_ + 1;
  if (mask_ > max_mask_) mask_ = max_mask_;
  last_key_ = 0;
}

void VoxelGrid::grow() noexcept {
  for (const std::uint32_t s : used_) table_[s].key = 0;
  used_.clear();
  mask_ = 2 * mask_ + 1;
  for (std::size_t a = 0; a < keys_.size(); ++a) {
    std::size_t s = hash_cell(keys_[a]) & mask_;
    while (table_[s].key != 0) s = (s + 1) & mask_;
    table_[s] = {keys_[a], static_cast<std::uint32_t>(a)};
    used_.push_back(static_cast<std::uint32_t>(s));
  }
}

void VoxelGrid::add(float x, float y, float z, float intensity, std::uint16_t ring, std::uint32_t t_ns) noexcept {
  if (table_.empty()) return;
  const auto inv = static_cast<float>(inv_leaf_);
  const std::uint64_t key = pack_cell(floor_to_int(x * inv), floor_to_int(y * inv), floor_to_int(z * inv)) + 1U;
  std::uint32_t slot_acc = last_acc_;
  if (key != last_key_) {
    std::size_t s = hash_cell(key) & mask_;
    while (table_[s].key != 0 && table_[s].key != key) s = (s + 1) & mask_;
    if (table_[s].key == 0) {
      if (acc_.size() >= acc_.capacity() || 2 * acc_.size() > max_mask_) {  // full: refuse, never allocate
        ++dropped_;
        return;
      }
      if (2 * acc_.size() > mask_) {  // half full: double the part in use (within max_mask_)
        grow();
        s = hash_cell(key) & mask_;
        while (table_[s].key != 0) s = (s + 1) & mask_;
      }
      table_[s] = {key, static_cast<std::uint32_t>(acc_.size())};
      used_.push_back(static_cast<std::uint32_t>(s));
      acc_.push_back({0.0, 0.0, 0.0, 0.0, 0, 0, ring});
      keys_.push_back(key);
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
  last_voxels_ = acc_.size();
}

void VoxelGrid::filter(const PointCloud& in, const std::vector<std::uint32_t>& idx, double leaf, PointCloud& out) noexcept {
  begin(leaf, idx.size());
  for (const std::uint32_t p : idx) add(in.x[p], in.y[p], in.z[p], in.intensity[p], in.ring[p], in.t_offset_ns[p]);
  finish(out);
}

}  // namespace rt
