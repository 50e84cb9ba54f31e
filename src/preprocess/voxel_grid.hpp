// Hashed voxel grid: one output point per occupied voxel, at the centroid of
// the voxel's points (the semantics of pcl::VoxelGrid), in O(n).
//
// An open-addressing hash table keyed by the packed voxel index replaces
// PCL's sort; its capacity is reserved once (reserve()), and only the slots
// touched by a frame are cleared afterwards, so a warm filter does not
// allocate. A call starts on a part of the table sized for the previous
// call's voxels (a few hundred kB that stay in cache, not tens of MB sized
// for every input point) and doubles it by rehashing when half full, up to
// the part sized for its input. Output order is the order in which voxels
// were first hit, which makes the result deterministic for a given input and
// independent of the table size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/point_cloud.hpp"

namespace rt {

class VoxelGrid {
 public:
  // Capacity for `max_points` input points per call.
  void reserve(std::size_t max_points);
  // Appends the centroids of the voxels of `in` (indices `idx`) to `out`.
  // Every column is averaged (intensity, time offset); ring is taken from the
  // voxel's first point. Points beyond the reserved capacity are ignored
  // (counted in dropped()). `leaf` [m] > 0.
  void filter(const PointCloud& in, const std::vector<std::uint32_t>& idx, double leaf, PointCloud& out) noexcept;
  // The same in three steps, for a caller that filters and bins in one pass:
  // begin() with the number of points to come (at most), add() each point,
  // finish() to append the centroids to `out`.
  void begin(double leaf, std::size_t n_hint) noexcept;
  void add(float x, float y, float z, float intensity, std::uint16_t ring, std::uint32_t t_ns) noexcept;
  void finish(PointCloud& out) noexcept;
  // A hint that the point (x, y, z) will be add()ed soon: starts loading its
  // table slot (a cache miss per point on large frames otherwise).
  void prefetch(float x, float y, float z) const noexcept;
  std::size_t dropped() const noexcept { return dropped_; }

 private:
  struct Acc {
    double x, y, z, i;
    std::uint64_t t;
    std::uint32_t n;
    std::uint16_t ring;
  };
  struct Slot {
    std::uint64_t key;  // packed voxel index + 1 (0 = empty slot)
    std::uint32_t acc;  // index into acc_
  };
  std::vector<Slot> table_;          // key and value side by side: one cache miss per probe
  std::vector<std::uint32_t> used_;  // slots touched in this call
  std::vector<Acc> acc_;
  std::vector<std::uint64_t> keys_;  // per voxel (acc_ index): its key, for rehashing
  std::size_t mask_ = 0;             // of the part of the table in use
  std::size_t max_mask_ = 0;         // of the part this call may grow to (sized for its input)
  std::size_t last_voxels_ = 0;      // voxels of the previous call
  std::size_t dropped_ = 0;
  double inv_leaf_ = 10.0;
  std::uint64_t last_key_ = 0;  // consecutive points often share a voxel
  std::uint32_t last_acc_ = 0;

  void grow() noexcept;
};

// Packs a 3D integer cell index (each coordinate within +-2^20) into 63 bits.
inline std::uint64_t pack_cell(std::int64_t ix, std::int64_t iy, std::int64_t iz) noexcept {
  constexpr std::int64_t kOff = 1 << 20;
  constexpr std::uint64_t kMask = (1U << 21) - 1U;
  return ((static_cast<std::uint64_t>(ix + kOff) & kMask) << 42) | ((static_cast<std::uint64_t>(iy + kOff) & kMask) << 21) |
         (static_cast<std::uint64_t>(iz + kOff) & kMask);
}

// floor() as an inline integer operation: on the baseline x86-64 ISA (no
// SSE4.1 round instruction) std::floor is a libm call per coordinate.
inline std::int64_t floor_to_int(float v) noexcept {
  const auto i = static_cast<std::int64_t>(v);
  return static_cast<float>(i) > v ? i - 1 : i;
}

// A mixing hash for packed cells (splitmix64 finaliser).
inline std::uint64_t hash_cell(std::uint64_t k) noexcept {
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  k ^= k >> 31;
  return k;
}

inline void VoxelGrid::prefetch(float x, float y, float z) const noexcept {
  if (table_.empty()) return;
  const auto inv = static_cast<float>(inv_leaf_);
  const std::uint64_t key = pack_cell(floor_to_int(x * inv), floor_to_int(y * inv), floor_to_int(z * inv)) + 1U;
  __builtin_prefetch(&table_[hash_cell(key) & mask_]);
}

}  // namespace rt
