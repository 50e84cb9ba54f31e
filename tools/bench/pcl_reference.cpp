#include "pcl_reference.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <array>
#include <chrono>
#include <cmath>
#include <limits>

namespace rt::bench {
namespace {
constexpr double kPi = 3.14159265358979323846;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Zhang et al. 2017, Algorithm 1 with the closeness criterion (Algorithm 4):
// for each theta project on e1 = (cos, sin), e2 = (-sin, cos); the score sums
// 1 / max(min(d1, d2), d0) where d1, d2 are the distances to the nearer
// boundary of each projection. Written independently of src/detect, as a
// plain reference.
ReferenceBox fit_plain_lshape(const std::vector<double>& x, const std::vector<double>& y, double step, double d0) {
  const std::size_t n = x.size();
  // Extents of the projections on e1 and e2 at theta: c1min, c1max, c2min, c2max.
  auto extents = [&](double c, double s) {
    std::array<double, 4> e{std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
    for (std::size_t i = 0; i < n; ++i) {
      const double a = x[i] * c + y[i] * s, b = -x[i] * s + y[i] * c;
      e[0] = std::min(e[0], a);
      e[1] = std::max(e[1], a);
      e[2] = std::min(e[2], b);
      e[3] = std::max(e[3], b);
    }
    return e;
  };
  double best_score = -1.0, best_theta = 0.0;
  const int steps = static_cast<int>(std::floor((kPi / 2.0) / step - 1e-9)) + 1;  // [0, 90)
  for (int k = 0; k < steps; ++k) {
    const double th = k * step;
    const double c = std::cos(th), s = std::sin(th);
    const auto e = extents(c, s);
    double score = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = x[i] * c + y[i] * s, b = -x[i] * s + y[i] * c;
      const double d1 = std::min(e[1] - a, a - e[0]);
      const double d2 = std::min(e[3] - b, b - e[2]);
      score += 1.0 / std::max(std::min(d1, d2), d0);
    }
    if (score > best_score) {
      best_score = score;
      best_theta = th;
    }
  }
  const double c = std::cos(best_theta), s = std::sin(best_theta);
  const auto e = extents(c, s);
  ReferenceBox r;
  const double ma = 0.5 * (e[0] + e[1]), mb = 0.5 * (e[2] + e[3]);
  r.x = ma * c - mb * s;
  r.y = ma * s + mb * c;
  r.yaw = best_theta;
  r.l = e[1] - e[0];
  r.w = e[3] - e[2];
  return r;
}
}  // namespace

struct PclReference::Impl {
  ReferenceParams p;
  pcl::PointCloud<pcl::PointXYZ>::Ptr in{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ>::Ptr voxels{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ>::Ptr scaled{new pcl::PointCloud<pcl::PointXYZ>};  // z scaled for clustering
  std::vector<double> gx, gy;
};

PclReference::PclReference(const ReferenceParams& params) : impl_(new Impl) { impl_->p = params; }
PclReference::~PclReference() { delete impl_; }

void PclReference::run(const PointCloud& cloud, std::vector<ReferenceBox>& out, ReferenceTimes& times) {
  Impl& m = *impl_;
  out.clear();
  m.in->clear();
  m.in->reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) m.in->push_back(pcl::PointXYZ(cloud.x[i], cloud.y[i], cloud.z[i]));
  m.in->width = static_cast<std::uint32_t>(m.in->size());
  m.in->height = 1;

  times = {};
  if (m.in->empty()) return;  // PCL's KdTree refuses an empty cloud (and says so on stderr)
  auto t0 = std::chrono::steady_clock::now();
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(m.in);
  const auto leaf = static_cast<float>(m.p.leaf);
  vg.setLeafSize(leaf, leaf, leaf);
  vg.filter(*m.voxels);
  times.voxel_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  // The same distance as ours: height weighted by z_weight (0 = in the ground plane).
  *m.scaled = *m.voxels;
  for (auto& q : m.scaled->points) q.z *= static_cast<float>(m.p.z_weight);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(m.scaled);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(m.p.tolerance);
  ec.setMinClusterSize(m.p.min_points);
  ec.setMaxClusterSize(m.p.max_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(m.scaled);
  ec.extract(clusters);
  times.cluster_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  const double step = m.p.step_deg * kPi / 180.0;
  for (const pcl::PointIndices& c : clusters) {
    double sx = 0, sy = 0;
    for (const int i : c.indices) {
      sx += (*m.voxels)[static_cast<std::size_t>(i)].x;
      sy += (*m.voxels)[static_cast<std::size_t>(i)].y;
    }
    const auto n = static_cast<double>(c.indices.size());
    const double cx = sx / n, cy = sy / n;
    m.gx.clear();
    m.gy.clear();
    for (const int i : c.indices) {
      m.gx.push_back((*m.voxels)[static_cast<std::size_t>(i)].x - cx);
      m.gy.push_back((*m.voxels)[static_cast<std::size_t>(i)].y - cy);
    }
    ReferenceBox b = fit_plain_lshape(m.gx, m.gy, step, m.p.d0);
    b.cx = cx;
    b.cy = cy;
    b.x += cx;
    b.y += cy;
    b.points = static_cast<std::uint32_t>(c.indices.size());
    out.push_back(b);
  }
  times.fit_ms = ms_since(t0);
}

}  // namespace rt::bench
