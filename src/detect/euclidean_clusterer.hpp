// Euclidean clustering over a hashed grid (paper, section "Object
// Detection"; the semantics of pcl::EuclideanClusterExtraction: two points are
// connected when their distance is <= the tolerance, a cluster is a connected
// component). Cells are small enough that any two points of one cell are
// within the tolerance (edge 0.99 tol / sqrt(2) in the ground plane, / sqrt(3)
// in 3D), so a cell is one component without a distance test; neighbouring
// cells (offsets up to 2 cells) are joined by the first pair of points within
// the tolerance, and skipped when their bounding boxes are too far apart or
// they already share a component. Components are built with a union-find.
// Cost is linear in the points for a bounded density (the voxel grid bounds
// it); scratch is reserved once.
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
  struct CellBox {
    float x0, x1, y0, y1, z0, z1;  // bounds of the cell's points (z weighted)
  };
  std::vector<Slot> table_;              // key and value side by side: one cache miss per probe
  std::vector<std::uint32_t> used_;      // touched slots
  std::vector<std::uint64_t> cell_key_;  // per cell: its key
  std::vector<std::int32_t> cell_ix_, cell_iy_, cell_iz_;
  std::vector<CellBox> cell_box_;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_pts_;
  std::vector<std::uint32_t> point_cell_;
  std::vector<std::uint64_t> coarse_key_;  // per point: its cell of edge `tolerance` (z weights other than 0 and 1)
  std::vector<std::uint32_t> parent_;
  std::vector<std::int32_t> label_;
  std::vector<std::uint32_t> count_;
  std::vector<std::uint32_t> order_;
  std::vector<ClusterRange> clusters_;
  std::size_t mask_ = 0;  // of the part of the table in use this call
  std::size_t cap_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace rt
