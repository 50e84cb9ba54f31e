// The PCL reference chain (issue 5): pcl::VoxelGrid -> pcl::EuclideanClusterExtraction
// with a pcl::search::KdTree -> a plain 1 deg L-shape search (closeness
// criterion, Zhang et al. 2017, Algorithms 1 and 4) over [0, 90) deg on every
// point of the cluster. Same parameters as the project's chain. Plain structs
// here; PCL is included in pcl_reference.cpp only (it compiles slowly).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/point_cloud.hpp"

namespace rt::bench {

struct ReferenceParams {
  double leaf = 0.1;       // [m] voxel leaf
  double tolerance = 0.5;  // [m] cluster tolerance
  double z_weight = 0.0;   // weight of height in the clustering distance (DetectionConfig::cluster_z_weight)
  int min_points = 5;      // [points]
  int max_points = 20000;  // [points] PCL drops larger clusters
  double step_deg = 1.0;   // [deg] L-shape search step
  double d0 = 0.01;        // [m] closeness floor
};

struct ReferenceBox {
  double cx = 0, cy = 0;     // centroid of the cluster's points [m]
  std::uint32_t points = 0;  // after the voxel grid
  double x = 0, y = 0;       // box centre [m]
  double yaw = 0;            // [rad] in [0, pi/2)
  double l = 0, w = 0;       // along yaw, across [m]
};

struct ReferenceTimes {
  double voxel_ms = 0, cluster_ms = 0, fit_ms = 0;
  double total() const noexcept { return voxel_ms + cluster_ms + fit_ms; }
};

class PclReference {
 public:
  explicit PclReference(const ReferenceParams& params);
  ~PclReference();
  PclReference(const PclReference&) = delete;
  PclReference& operator=(const PclReference&) = delete;
  // Runs the chain on base-frame points; fills `out` (one entry per cluster).
  void run(const PointCloud& in, std::vector<ReferenceBox>& out, ReferenceTimes& times);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace rt::bench
