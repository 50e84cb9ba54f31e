// The clusterer (cells of edge 0.99 tol / sqrt(d), a cell is one component)
// reproduces the reference (cells of edge tol, every pair in a cell tested,
// reference_clusterer.hpp) exactly: the same clusters with the same points in
// the same order, for BEV, 3D and intermediate z weights, on voxelised
// objects, on random clouds, with non-finite and absurd coordinates.
#include <catch2/catch.hpp>

#include <limits>
#include <random>

#include "reference_clusterer.hpp"

using rt::PointCloud;

namespace {

// Objects on a 0.1 m voxel lattice (what the voxel grid hands on), with gaps
// around the tolerance between some of them, and scattered points.
PointCloud voxel_scene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  PointCloud pc;
  for (int o = 0; o < 25; ++o) {
    const float cx = 40.0F * u(rng) - 5.0F, cy = 30.0F * u(rng) - 15.0F;
    const float l = 0.4F + 4.0F * u(rng), w = 0.4F + 1.6F * u(rng), h = 0.3F + 2.5F * u(rng);
    for (float x = 0.0F; x < l; x += 0.1F) {
      for (float y = 0.0F; y < w; y += 0.1F) {
        for (float z = 0.0F; z < h; z += 0.1F) {
          if (u(rng) < 0.55F) continue;  // a partly visible surface
          pc.push_back(cx + x + 0.01F * u(rng), cy + y + 0.01F * u(rng), z + 0.05F);
        }
      }
    }
    // A neighbour 0.4 .. 0.8 m away (around the tolerance).
    if (o % 3 == 0) {
      const float gap = 0.4F + 0.4F * u(rng);
      for (float y = 0.0F; y < w; y += 0.1F) {
        for (float z = 0.0F; z < h; z += 0.1F) pc.push_back(cx + l + gap, cy + y, z + 0.05F);
      }
    }
  }
  for (int i = 0; i < 300; ++i) pc.push_back(50.0F * u(rng) - 10.0F, 40.0F * u(rng) - 20.0F, 3.0F * u(rng));
  return pc;
}

void expect_same(const rt::EuclideanClusterer& a, const rt::reference::ReferenceClusterer& b) {
  REQUIRE(a.clusters().size() == b.clusters().size());
  for (std::size_t c = 0; c < a.clusters().size(); ++c) {
    REQUIRE(a.clusters()[c].begin == b.clusters()[c].begin);
    REQUIRE(a.clusters()[c].end == b.clusters()[c].end);
  }
  REQUIRE(a.indices() == b.indices());
  REQUIRE(a.dropped() == b.dropped());
}

}  // namespace

TEST_CASE("Clustering reproduces the reference grid clusterer exactly", "[detect][cluster]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (unsigned seed = 1; seed <= 4; ++seed) {
    PointCloud pc = voxel_scene(seed);
    // Non-finite and absurd points, and a pair of absurd points close to each other.
    pc.push_back(nan, 1.0F, 1.0F);
    pc.push_back(1.0F, inf, 0.5F);
    pc.push_back(5.0F, 5.0F, nan);
    pc.push_back(3.0e6F, 2.0F, 0.5F);
    pc.push_back(3.0e6F, 2.1F, 0.5F);
    pc.push_back(-2.0e4F, 1.0F, 0.5F);
    pc.push_back(-2.0e4F, 1.2F, 0.5F);
    for (const float w : {0.0F, 1.0F, 0.37F}) {
      for (const double tol : {0.5, 0.35, 0.23}) {
        for (const std::uint32_t min_pts : {1U, 5U}) {
          INFO("seed " << seed << ", z weight " << w << ", tolerance " << tol << ", min points " << min_pts);
          rt::EuclideanClusterer a;
          rt::reference::ReferenceClusterer b;
          a.reserve(pc.size());
          b.reserve(pc.size());
          a.cluster(pc, tol, min_pts, w);
          b.cluster(pc, tol, min_pts, w);
          CHECK(a.clusters().size() > 10);
          expect_same(a, b);
          // A second call on the same scratch gives the same (nothing left over).
          a.cluster(pc, tol, min_pts, w);
          expect_same(a, b);
        }
      }
    }
  }
  // Random clouds (no lattice) and a capacity below the input.
  for (unsigned seed = 11; seed <= 14; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-4.0F, 4.0F);
    PointCloud pc;
    for (int i = 0; i < 1500; ++i) pc.push_back(u(rng), u(rng), u(rng) * 0.3F);
    for (const float w : {0.0F, 1.0F, 0.5F}) {
      rt::EuclideanClusterer a;
      rt::reference::ReferenceClusterer b;
      a.reserve(1200);
      b.reserve(1200);
      a.cluster(pc, 0.3, 1, w);
      b.cluster(pc, 0.3, 1, w);
      expect_same(a, b);
    }
  }
}
