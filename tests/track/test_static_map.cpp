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
