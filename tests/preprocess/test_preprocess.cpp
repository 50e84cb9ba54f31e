#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "core/mounting.hpp"
#include "preprocess/preprocessor.hpp"

using rt::PointCloud;

namespace {
// Sensor-frame point that lands at base point (x, y, z).
std::array<double, 3> to_sensor(const rt::MountingConfig& m, double x, double y, double z) {
  return rt::sensor_to_base(m).inverse().apply(x, y, z);
}
void push_base(PointCloud& in, const rt::MountingConfig& m, double x, double y, double z) {
  const auto p = to_sensor(m, x, y, z);
  in.push_back(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]));
}
}  // namespace

TEST_CASE("Preprocessor applies T_s->b of core/mounting.hpp", "[preprocess]") {
  rt::MountingConfig m;  // the paper's node: 5.9 m, pitch 20, roll 180
  rt::PreprocessConfig c;
  c.voxel_leaf = 0.01;
  rt::Preprocessor pre(m, c, 1000);
  PointCloud in, out;
  out.reserve(1000);
  in.push_back(10.0F, 0.0F, 0.0F);  // straight ahead of the sensor, 10 m
  rt::PreprocessStats st;
  pre.process(in, out, st);
  REQUIRE(out.size() == 1);
  const auto expect = rt::sensor_to_base(m).apply(10.0, 0.0, 0.0);
  // Pitch 20 deg down from 5.9 m: 10 m ahead lands at z = 5.9 - 10 sin 20 = 2.48 m.
  CHECK(expect[2] == Approx(5.9 - 10.0 * std::sin(20.0 * 3.14159265358979 / 180.0)));
  CHECK(out.x[0] == Approx(expect[0]).margin(0.006));
  CHECK(out.y[0] == Approx(expect[1]).margin(0.006));
  CHECK(out.z[0] == Approx(expect[2]).margin(0.006));
}

TEST_CASE("Preprocessor counts the points left after each step", "[preprocess]") {
  rt::MountingConfig m;
  rt::PreprocessConfig c;
  c.static_boxes.push_back({{14.0, -1.0, 0.0}, {16.0, 1.0, 3.0}});
  rt::Preprocessor pre(m, c, 1000);
  PointCloud in, out;
  out.reserve(1000);
  // 10 ground points, 5 far beyond 30 m range, 7 in the crop box, 4 objects in
  // one voxel, 3 in separate voxels, 2 outside the 120 deg FOV (behind).
  for (int i = 0; i < 10; ++i) push_base(in, m, 8.0 + i, 2.0, 0.05);
  for (int i = 0; i < 5; ++i) push_base(in, m, 40.0 + i, 0.0, 1.0);
  for (int i = 0; i < 7; ++i) push_base(in, m, 15.0, -0.5 + 0.1 * i, 1.0);
  for (int i = 0; i < 4; ++i) push_base(in, m, 10.01 + 0.02 * i, 3.01, 1.01 + 0.02 * i);
  for (int i = 0; i < 3; ++i) push_base(in, m, 12.05 + i, -3.05, 1.05);
  // Behind the sensor: base x negative (sensor x points forward and down).
  push_base(in, m, -8.0, 0.0, 1.0);
  push_base(in, m, -6.0, 1.0, 1.0);
  rt::PreprocessStats st;
  pre.process(in, out, st);
  CHECK(st.input == 31);
  CHECK(st.after_range == 31 - 5 - 2);
  CHECK(st.after_ground == st.after_range - 10);
  CHECK(st.after_static == st.after_ground - 7);
  CHECK(st.after_static == 7);
  CHECK(st.after_voxel == 4);
  REQUIRE(out.size() == 4);
  // The four points in one voxel become their centroid (pcl::VoxelGrid semantics).
  bool found = false;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (std::abs(out.x[i] - 10.04) < 0.01 && std::abs(out.y[i] - 3.01) < 0.01 && std::abs(out.z[i] - 1.04) < 0.01) found = true;
  }
  CHECK(found);
}

TEST_CASE("Voxel grid equals a brute-force centroid per voxel, and does not grow its buffers", "[preprocess]") {
  rt::MountingConfig m;
  m.height = 0.0;
  m.roll_deg = 0.0;
  m.pitch_deg = 0.0;
  rt::PreprocessConfig c;
  c.ground_z = -100.0;
  c.ground_fit_band = 0.0;  // flat ground: the voxels are compared in the input's z
  c.max_z = 100.0;
  c.min_range = 0.0;
  c.fov_deg = 360.0;
  rt::Preprocessor pre(m, c, 5000);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3.0F, 3.0F);
  PointCloud in, out;
  out.reserve(5000);
  for (int i = 0; i < 5000; ++i) in.push_back(u(rng), u(rng), u(rng) * 0.2F);
  rt::PreprocessStats st;
  pre.process(in, out, st);
  std::map<std::tuple<int, int, int>, std::array<double, 4>> ref;
  for (std::size_t i = 0; i < in.size(); ++i) {
    auto& a = ref[{static_cast<int>(std::floor(in.x[i] / 0.1)), static_cast<int>(std::floor(in.y[i] / 0.1)),
                   static_cast<int>(std::floor(in.z[i] / 0.1))}];
    a[0] += in.x[i];
    a[1] += in.y[i];
    a[2] += in.z[i];
    a[3] += 1;
  }
  REQUIRE(out.size() == ref.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto key = std::make_tuple(static_cast<int>(std::floor(out.x[i] / 0.1)), static_cast<int>(std::floor(out.y[i] / 0.1)),
                                     static_cast<int>(std::floor(out.z[i] / 0.1)));
    REQUIRE(ref.count(key) == 1);
    const auto& a = ref[key];
    CHECK(out.x[i] == Approx(a[0] / a[3]).margin(1e-4));
    CHECK(out.y[i] == Approx(a[1] / a[3]).margin(1e-4));
  }
  const auto cap = out.capacity();
  for (int k = 0; k < 3; ++k) pre.process(in, out, st);
  CHECK(out.capacity() == cap);
  CHECK(st.dropped_capacity == 0);
}

TEST_CASE("Preprocessor refuses points beyond its reserved capacity without growing", "[preprocess]") {
  rt::MountingConfig m;
  rt::PreprocessConfig c;
  rt::Preprocessor pre(m, c, 10);
  PointCloud in, out;
  out.reserve(100);
  for (int i = 0; i < 20; ++i) push_base(in, m, 5.0 + i, 0.0, 1.0);
  rt::PreprocessStats st;
  pre.process(in, out, st);
  CHECK(st.input == 20);
  CHECK(st.dropped_capacity == 10);
  CHECK(st.after_voxel == 10);
}

TEST_CASE("Ground removal follows a sloped ground plane, heights are above it", "[preprocess]") {
  rt::MountingConfig m;  // the paper's node
  rt::PreprocessConfig c;
  c.voxel_leaf = 0.01;
  rt::Preprocessor pre(m, c, 20000);
  PointCloud in, out;
  out.reserve(20000);
  // Ground rising 2 % along x (0.5 m at 25 m), sampled on a 0.5 m lattice,
  // and a 1 m high wall of points standing on it at x = 20.
  const double slope = 0.02;
  for (double x = 2.0; x <= 28.0; x += 0.5) {
    for (double y = -8.0; y <= 8.0; y += 0.5) push_base(in, m, x, y, slope * x);
  }
  for (double y = -1.0; y <= 1.0; y += 0.1) {
    for (double h = 0.3; h <= 1.0; h += 0.1) push_base(in, m, 20.0, y, slope * 20.0 + h);
  }
  rt::PreprocessStats st;
  pre.process(in, out, st);
  CHECK(pre.ground_plane()[0] == Approx(slope).margin(2e-3));
  CHECK(std::abs(pre.ground_plane()[1]) < 2e-3);
  CHECK(std::abs(pre.ground_plane()[2]) < 0.05);
  // Every ground point is removed (a flat threshold would keep those beyond 10 m) ...
  std::size_t wall = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    CHECK(std::abs(out.x[i] - 20.0) < 0.05);
    wall += std::abs(out.x[i] - 20.0) < 0.05 ? 1U : 0U;
    // ... and the wall's points keep their height above the ground (0.3 .. 1.0 m).
    CHECK(out.z[i] > 0.25F);
    CHECK(out.z[i] < 1.05F);
  }
  CHECK(wall == 21U * 8U);
  // ground_fit_band = 0 is the paper's flat threshold: the far ground survives.
  c.ground_fit_band = 0.0;
  pre.reconfigure(m, c);
  pre.process(in, out, st);
  CHECK(out.size() > 21U * 8U);
}
