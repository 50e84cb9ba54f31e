#include <catch2/catch.hpp>

#include "track/static_map.hpp"

TEST_CASE("Static map zones and t_delete", "[track][map]") {
  rt::TrackingConfig cfg;
  CHECK(rt::map_zone(cfg.areas, 5.0, 5.0) == rt::MapZone::kVisible);  // no map: visible everywhere
  rt::MapArea vis;
  vis.vertices = {{0.0, -10.0}, {30.0, -10.0}, {30.0, 10.0}, {0.0, 10.0}};
  rt::MapArea occ;
  occ.kind = rt::MapArea::Kind::kOccluded;
  occ.vertices = {{20.0, 0.0}, {25.0, 0.0}, {25.0, 5.0}, {20.0, 5.0}};  // behind a kiosk
  cfg.areas = {vis, occ};
  CHECK(rt::map_zone(cfg.areas, 10.0, 0.0) == rt::MapZone::kVisible);
  CHECK(rt::map_zone(cfg.areas, 22.0, 2.0) == rt::MapZone::kOccluded);
  CHECK(rt::map_zone(cfg.areas, 40.0, 0.0) == rt::MapZone::kOutside);
  CHECK(rt::delete_time(cfg, rt::MapZone::kVisible) == 1.0);
  CHECK(rt::delete_time(cfg, rt::MapZone::kOccluded) == 2.0);
  CHECK(rt::delete_time(cfg, rt::MapZone::kOutside) == 0.0);
  // A concave polygon (an L), clockwise.
  const std::vector<std::array<double, 2>> ell = {{0, 0}, {0, 4}, {1, 4}, {1, 1}, {4, 1}, {4, 0}};
  CHECK(rt::point_in_polygon(ell, 0.5, 3.0));
  CHECK(rt::point_in_polygon(ell, 3.0, 0.5));
  CHECK_FALSE(rt::point_in_polygon(ell, 3.0, 3.0));
}

TEST_CASE("Distance to a polygon and the nearest lane along an axis", "[track][map]") {
  const std::vector<std::array<double, 2>> ell = {{0, 0}, {0, 4}, {1, 4}, {1, 1}, {4, 1}, {4, 0}};
  CHECK(rt::distance_to_polygon(ell, 0.5, 0.5) == 0.0);          // inside
  CHECK(rt::distance_to_polygon(ell, 3.0, 3.0) == Approx(2.0));  // to the edge y = 1
  CHECK(rt::distance_to_polygon(ell, 6.0, 0.5) == Approx(2.0));  // to the edge x = 4
  CHECK(rt::distance_to_polygon(ell, 7.0, 5.0) == Approx(5.0));  // to the corner (4, 1)
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  rt::Lane along, across;
  along.vertices = {{0, 0}, {10, 0}, {10, 3}, {0, 3}};
  along.heading_deg = 180.0;
  across.vertices = {{12, 4}, {15, 4}, {15, 30}, {12, 30}};
  across.heading_deg = -90.0;
  const std::vector<rt::Lane> lanes = {along, across};
  // At (13, 1.5), a box along x: the lane across (2.5 m away) is skipped, the one along it (3 m) taken.
  CHECK(rt::lane_along(lanes, 13.0, 1.5, 0.0, 5.0, 30.0 * kDeg) == &lanes[0]);
  CHECK(rt::lane_along(lanes, 13.0, 1.5, 0.0, 2.9, 30.0 * kDeg) == nullptr);  // beyond reach
  // A box along y takes the lane across the road.
  CHECK(rt::lane_along(lanes, 13.0, 1.5, 90.0 * kDeg, 5.0, 30.0 * kDeg) == &lanes[1]);
}
