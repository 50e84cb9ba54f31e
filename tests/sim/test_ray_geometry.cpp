// Ray intersections against hand-computed cases.
#include <catch2/catch.hpp>
#include <cmath>

#include "sim/ray_geometry.hpp"
#include "sim/sensor_model.hpp"

using rt::sim::Vec3;

TEST_CASE("ray_box: axis-aligned, rotated, from above, missing, inside, beyond t_max", "[sim][geometry]") {
  const Vec3 o{0, 0, 0};
  // Box centre (10, 0, 0), half sizes 1 x 1 x 1: the near face is at x = 9.
  CHECK(rt::sim::ray_box(o, {1, 0, 0}, {10, 0, 0}, 0.0, 1, 1, 1, 100) == Approx(9.0));
  // Rotated 45 deg: a corner points at the sensor, sqrt(2) before the centre.
  CHECK(rt::sim::ray_box(o, {1, 0, 0}, {10, 0, 0}, M_PI / 4, 1, 1, 1, 100) == Approx(10.0 - std::sqrt(2.0)));
  // Half length 2 along the box's own x, yawed 90 deg: along the world x axis it is 1 deep.
  CHECK(rt::sim::ray_box(o, {1, 0, 0}, {10, 0, 0}, M_PI / 2, 2, 1, 1, 100) == Approx(9.0));
  // From above onto the roof at z = 1.5 (box centre z 0.75, half height 0.75).
  CHECK(rt::sim::ray_box({10, 0, 10}, {0, 0, -1}, {10, 0, 0.75}, 0.3, 2.3, 0.9, 0.75, 100) == Approx(8.5));
  // A diagonal ray: from (0, 0, 5.9) towards the ground at 45 deg hits the face x = 4 at z = 1.9.
  const double s = std::sqrt(0.5);
  CHECK(rt::sim::ray_box({0, 0, 5.9}, {s, 0, -s}, {5, 0, 1}, 0.0, 1, 1, 1, 100) ==
        Approx(5.9 * std::sqrt(2.0) - 1.9 * std::sqrt(2.0)).epsilon(1e-9));
  CHECK(rt::sim::ray_box(o, {0, 1, 0}, {10, 0, 0}, 0.0, 1, 1, 1, 100) < 0);
  CHECK(rt::sim::ray_box({10, 0, 0}, {1, 0, 0}, {10, 0, 0}, 0.0, 1, 1, 1, 100) < 0);
  CHECK(rt::sim::ray_box(o, {1, 0, 0}, {10, 0, 0}, 0.0, 1, 1, 1, 8.5) < 0);
}

TEST_CASE("ray_plane: flat and sloped ground", "[sim][geometry]") {
  const double s = std::sin(M_PI / 4), c = std::cos(M_PI / 4);
  CHECK(rt::sim::ray_plane({0, 0, 5.9}, {c, 0, -s}, 0, 0, 0, 100) == Approx(5.9 / s));
  // z = 0.1 x: 5.9 - t s = 0.1 t c.
  CHECK(rt::sim::ray_plane({0, 0, 5.9}, {c, 0, -s}, 0.1, 0, 0, 100) == Approx(5.9 / (s + 0.1 * c)));
  CHECK(rt::sim::ray_plane({0, 0, 5.9}, {1, 0, 0}, 0, 0, 0, 100) < 0);  // parallel
  CHECK(rt::sim::ray_plane({0, 0, 5.9}, {0, 0, 1}, 0, 0, 0, 100) < 0);  // upwards
}

TEST_CASE("ray_cylinder and ray_sphere", "[sim][geometry]") {
  CHECK(rt::sim::ray_cylinder({0, 0, 1}, {1, 0, 0}, 5, 0, 0.5, 0, 3, 100) == Approx(4.5));
  CHECK(rt::sim::ray_cylinder({0, 0, 4}, {1, 0, 0}, 5, 0, 0.5, 0, 3, 100) < 0);               // above the top
  CHECK(rt::sim::ray_cylinder({5, 0, 10}, {0, 0, -1}, 5, 0, 0.5, 0, 3, 100) == Approx(7.0));  // onto the cap
  CHECK(rt::sim::ray_cylinder({0, 0.6, 1}, {1, 0, 0}, 5, 0, 0.5, 0, 3, 100) < 0);             // passes beside
  CHECK(rt::sim::ray_sphere({0, 0, 0}, {1, 0, 0}, {10, 0, 0}, 2, 100) == Approx(8.0));
  CHECK(rt::sim::ray_sphere({0, 0, 0}, {1, 0, 0}, {10, 2.5, 0}, 2, 100) < 0);
}

TEST_CASE("sensor presets: windows, pixel counts and the xyz formula", "[sim][sensor]") {
  rt::sim::SensorSpec spec;
  spec.preset = "os1-128";
  const auto os1 = rt::sim::make_sensor_model(spec);
  CHECK(os1.columns_per_frame == 1024);
  CHECK(os1.window_first == 341);
  CHECK(os1.window_last == 682);
  spec.preset = "e1r";
  const auto e1r = rt::sim::make_sensor_model(spec);
  CHECK(e1r.pixels_per_frame() == 209 * 128);  // about 26k
  CHECK(e1r.altitude_deg.front() == Approx(45.0));
  CHECK(e1r.altitude_deg.back() == Approx(-45.0));
  // The window is centred on the sensor's +x axis: the middle column looks along +x.
  const auto mid = rt::sim::pixel_ray_sensor(e1r, e1r.columns_per_frame / 2, 64);
  CHECK(mid.dir[0] > 0.99);
  CHECK(std::abs(mid.dir[1]) < 1e-9);
  // The ends of the window are +-60 deg (e1r: no per-beam azimuth offsets).
  const auto left = rt::sim::pixel_ray_sensor(e1r, e1r.window_first, 64);
  const auto right = rt::sim::pixel_ray_sensor(e1r, e1r.window_last, 64);
  CHECK(std::atan2(left.dir[1], left.dir[0]) * 180 / M_PI == Approx(60.0).margin(1e-6));
  CHECK(std::atan2(right.dir[1], right.dir[0]) * 180 / M_PI == Approx(-60.0).margin(1e-6));
  // os1-128: the beam's azimuth offset adds to the encoder angle: theta_a = -4.2 deg
  // for beam 0 turns the ray clockwise, to -4.2 deg in the sensor frame too.
  const auto l0 = rt::sim::pixel_ray_sensor(os1, os1.columns_per_frame / 2, 0);
  CHECK(std::atan2(l0.dir[1], l0.dir[0]) * 180 / M_PI == Approx(-4.2).margin(1e-6));
  // Range -> xyz is the ray: origin + (r - n) dir.
  for (const int b : {0, 17, 64, 127}) {
    const auto ray = rt::sim::pixel_ray_sensor(os1, 400, b);
    const auto p = rt::sim::ouster_xyz_sensor(os1, 400, b, 12345);
    for (std::size_t i = 0; i < 3; ++i)
      CHECK(p[i] == Approx(ray.origin[i] + (12.345 - os1.origin_to_beam_mm * 1e-3) * ray.dir[i]).margin(1e-9));
  }
  spec.preset = "vlp16";
  CHECK_THROWS_WITH(rt::sim::make_sensor_model(spec), Catch::Contains("vlp16"));
}
