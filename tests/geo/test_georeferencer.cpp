#include <catch2/catch.hpp>

#include <cmath>

#include "geo/georeferencer.hpp"

namespace {
constexpr double kPi = 3.14159265358979323846;

// Hand numbers, independent of GeographicLib: the WGS84 length of a degree
// (series of the meridian and parallel arcs), at latitude phi [deg].
double metres_per_deg_lat(double phi) {
  const double p = phi * kPi / 180.0;
  return 111132.954 - 559.822 * std::cos(2 * p) + 1.175 * std::cos(4 * p);
}
double metres_per_deg_lon(double phi) {
  const double p = phi * kPi / 180.0;
  return 111412.84 * std::cos(p) - 93.5 * std::cos(3 * p) + 0.118 * std::cos(5 * p);
}

rt::ObjectList one(double x, double y, double yaw) {
  rt::ObjectList l;
  rt::TrackedObject o;
  o.state = {x, y, 0.0, 0.0, yaw, 0.0};
  l.objects.push_back(o);
  return l;
}
}  // namespace

TEST_CASE("Georeferencing: 0.001 deg of latitude is ~111 m north", "[geo]") {
  rt::GeorefConfig cfg;  // 53.5232 N, -113.5263 E, heading 0: base +x points north
  const rt::Georeferencer g(cfg);
  const double m = 0.001 * metres_per_deg_lat(cfg.latitude_deg);
  CHECK(m == Approx(111.3).margin(0.1));
  auto l = one(m, 0.0, 0.0);
  g.apply(l);
  const auto& o = l.objects[0];
  CHECK(o.map_x == Approx(0.0).margin(1e-9));
  CHECK(o.map_y == Approx(m));
  CHECK(o.lat == Approx(cfg.latitude_deg + 0.001).margin(2e-7));  // 2e-7 deg = 2 cm
  CHECK(o.lon == Approx(cfg.longitude_deg).margin(1e-9));
  CHECK(o.map_yaw == Approx(kPi / 2));  // heading along +x = north = 90 deg CCW from east
}

TEST_CASE("Georeferencing: heading 90 turns base +x to the east, +y to the north", "[geo]") {
  rt::GeorefConfig cfg;
  cfg.heading_deg = 90.0;
  const rt::Georeferencer g(cfg);
  const double m = 0.001 * metres_per_deg_lon(cfg.latitude_deg);
  auto l = one(m, 20.0, 0.3);
  g.apply(l);
  const auto& o = l.objects[0];
  CHECK(o.map_x == Approx(m));
  CHECK(o.map_y == Approx(20.0));
  CHECK(o.lon == Approx(cfg.longitude_deg + 0.001).margin(2e-7));
  CHECK(o.lat == Approx(cfg.latitude_deg + 20.0 / metres_per_deg_lat(cfg.latitude_deg)).margin(2e-7));
  CHECK(o.map_yaw == Approx(0.3));
}

TEST_CASE("Georeferencing: a heading of 30 deg rotates positions and yaw consistently", "[geo]") {
  rt::GeorefConfig cfg;
  cfg.heading_deg = 30.0;
  cfg.latitude_deg = -33.86;  // southern hemisphere, eastern longitude
  cfg.longitude_deg = 151.21;
  const rt::Georeferencer g(cfg);
  auto l = one(10.0, 0.0, 0.0);
  g.apply(l);
  const auto& o = l.objects[0];
  // 10 m at 30 deg clockwise from north: east 5, north 8.66.
  CHECK(o.map_x == Approx(5.0));
  CHECK(o.map_y == Approx(10.0 * std::cos(kPi / 6)));
  CHECK(o.map_yaw == Approx(kPi / 3));  // 60 deg CCW from east
  CHECK(o.lat > cfg.latitude_deg);
  CHECK(o.lon > cfg.longitude_deg);
  CHECK((o.lat - cfg.latitude_deg) * metres_per_deg_lat(cfg.latitude_deg) == Approx(8.66).margin(0.01));
  CHECK((o.lon - cfg.longitude_deg) * metres_per_deg_lon(cfg.latitude_deg) == Approx(5.0).margin(0.01));
}
