// The blocked, vectorised preprocessing reproduces the point-by-point
// reference (reference_preprocess.hpp) bit for bit: the same points, in the
// same order, the same statistics and the same ground plane.
#include <catch2/catch.hpp>

#include <cstring>
#include <limits>
#include <random>

#include "reference_preprocess.hpp"

using rt::PointCloud;

namespace {

// A street scene in the base frame (sloped, noisy ground, boxes standing on
// it, walls, returns beyond range, a few non-finite ones), in the sensor frame.
PointCloud scene(const rt::MountingConfig& m, unsigned seed, std::size_t n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.03);
  const rt::RigidTransform inv = rt::sensor_to_base(m).inverse();
  PointCloud pc;
  pc.reserve(n);
  const double slope = 0.01 * (seed % 3);
  while (pc.size() < n) {
    const double kind = 0.5 * (u(rng) + 1.0);
    double x = 20.0 * u(rng) + 8.0, y = 25.0 * u(rng), z = 0.0;
    if (kind < 0.55) {
      z = slope * x + noise(rng);  // ground
    } else if (kind < 0.8) {
      z = slope * x + 0.2 + 1.8 * (0.5 * (u(rng) + 1.0));  // objects
      x = std::round(x / 3.0) * 3.0 + 0.8 * u(rng);
      y = std::round(y / 4.0) * 4.0 + 1.5 * u(rng);
    } else if (kind < 0.95) {
      z = 8.0 * (0.5 * (u(rng) + 1.0));  // facades, canopies
      y = u(rng) > 0.0 ? 17.0 : -17.0;
    } else if (kind < 0.98) {
      x = 60.0 * u(rng);  // far
      y = 60.0 * u(rng);
    } else {
      const float bad = u(rng) > 0.0 ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
      pc.push_back(bad, 1.0F, 1.0F, 1.0F, 3, 7);
      continue;
    }
    const auto p = inv.apply(x, y, z);
    pc.push_back(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]),
                 static_cast<float>(100.0 * (u(rng) + 1.0)), static_cast<std::uint16_t>(pc.size() % 128),
                 static_cast<std::uint32_t>(pc.size() * 1000U));
  }
  return pc;
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

}  // namespace

TEST_CASE("Preprocessor reproduces the point-by-point reference bit for bit", "[preprocess]") {
  rt::MountingConfig m;  // the paper's node: 5.9 m, pitch 20, roll 180
  const std::size_t cap = 20000;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    for (const double fov : {120.0, 200.0, 360.0}) {
      for (const double band : {0.3, 0.0}) {
        rt::PreprocessConfig c;
        c.fov_deg = fov;
        c.ground_fit_band = band;
        c.min_range = 0.5 + 0.25 * (seed % 2);
        c.voxel_leaf = seed % 2 == 0 ? 0.1 : 0.05;
        // Crop boxes: the facades, and one with bounds that are no float.
        c.static_boxes = {{{-30.0, 16.5, -1.0}, {40.0, 30.0, 30.0}},
                          {{-30.0, -30.0, -1.0}, {40.0, -16.5, 30.0}},
                          {{3.0000000001, -4.1234567, 0.3}, {6.0, 4.00000001, 1.7}}};
        // Sizes around the block length, and one beyond the capacity.
        const std::size_t n = seed == 6 ? cap + 333 : 2000U * seed + seed * 37U;
        const PointCloud in = scene(m, seed, n);
        rt::Preprocessor pre(m, c, cap);
        rt::VoxelGrid ref_voxel;
        ref_voxel.reserve(cap);
        std::array<double, 3> ref_ground{};
        PointCloud out, ref;
        out.reserve(cap);
        ref.reserve(cap);
        rt::PreprocessStats st, ref_st;
        pre.process(in, out, st);
        rt::reference::process(m, c, cap, ref_voxel, ref_ground, in, ref, ref_st);
        INFO("seed " << seed << ", fov " << fov << ", band " << band << ", " << n << " points");
        CHECK(st.input == ref_st.input);
        CHECK(st.after_range == ref_st.after_range);
        CHECK(st.after_ground == ref_st.after_ground);
        CHECK(st.after_static == ref_st.after_static);
        CHECK(st.after_voxel == ref_st.after_voxel);
        CHECK(st.dropped_capacity == ref_st.dropped_capacity);
        CHECK(std::memcmp(pre.ground_plane().data(), ref_ground.data(), sizeof ref_ground) == 0);
        CHECK(out.size() > 0);
        CHECK(same_bits(out.x, ref.x));
        CHECK(same_bits(out.y, ref.y));
        CHECK(same_bits(out.z, ref.z));
        CHECK(same_bits(out.intensity, ref.intensity));
        CHECK(same_bits(out.ring, ref.ring));
        CHECK(same_bits(out.t_offset_ns, ref.t_offset_ns));
      }
    }
  }
}
