// Euclidean clustering over a hashed 3D grid (paper, section "Object
// Detection"; the semantics of pcl::EuclideanClusterExtraction: two points are
// connected when their distance is <= the tolerance, a cluster is a connected
// component). Cells have the tolerance as edge, so every neighbour of a point
// is in its own or one of the 26 adjacent cells; components are built with a
// union-find over those candidate pairs. Cost is linear in the points for a
// bounded density (the voxel grid bounds it); scratch is reserved once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/point_cloud.hpp"

namespace rt {

struct ClusterRange {
  std::uint32_t begin = 0;  // into EuclideanClusterer::indices()
  std::uint32_t end = 0;
  std::uint32_t size() const noexcept { return end - begin; }
};

class EuclideanClusterer {
 public:
  void reserve(std::size_t max_points);
  // Clusters `pts`; clusters smaller than min_points are dropped. Points
  // beyond the reserved capacity are ignored (counted in dropped()).
  void cluster(const PointCloud& pts, double tolerance, std::uint32_t min_points) noexcept;

  const std::vector<ClusterRange>& clusters() const noexcept { return clusters_; }
  // Point indices grouped by cluster, in order of each cluster's first point.
  const std::vector<std::uint32_t>& indices() const noexcept { return order_; }
  std::size_t dropped() const noexcept { return dropped_; }

 private:
  std::uint32_t find(std::uint32_t i) noexcept;
  std::int32_t lookup(std::uint64_t key) const noexcept;

  std::vector<std::uint64_t> keys_;      // hash table: packed cell + 1, 0 = empty
  std::vector<std::int32_t> cell_id_;    // hash table: cell index
  std::vector<std::uint32_t> used_;      // touched slots
  std::vector<std::uint64_t> cell_key_;  // per cell: its key
  std::vector<std::int32_t> cell_ix_, cell_iy_, cell_iz_;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_pts_;
  std::vector<std::uint32_t> point_cell_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::int32_t> label_;
  std::vector<std::uint32_t> count_;
  std::vector<std::uint32_t> order_;
  std::vector<ClusterRange> clusters_;
  std::size_t mask_ = 0;
  std::size_t probe_mask_ = 0;  // part of the table used by the current call (<= mask_)
  std::size_t cap_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace rt
