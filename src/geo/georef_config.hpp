// Where the sensor node stands on the earth (paper, section "Definitions").
#pragma once

#include "core/config_fields.hpp"

namespace rt {

struct GeorefConfig {
  double latitude_deg = 53.5232;     // WGS84 of the base frame origin (below the sensor)
  double longitude_deg = -113.5263;  // (default: University of Alberta, as in the paper)
  double altitude_m = 670.0;         // ellipsoidal height of the ground [m]
  double heading_deg = 0.0;          // base +x axis, clockwise from north [deg]

  template <class V> void visit(V& v) {
    v.field("latitude_deg", latitude_deg,
            {.unit = "deg", .min = -90.0, .max = 90.0, .doc = "WGS84 latitude of the base frame origin"});
    v.field("longitude_deg", longitude_deg,
            {.unit = "deg", .min = -180.0, .max = 180.0, .doc = "WGS84 longitude of the base frame origin"});
    v.field("altitude_m", altitude_m,
            {.unit = "m", .min = -500.0, .max = 9000.0, .doc = "ellipsoidal height of the ground below the sensor"});
    v.field("heading_deg", heading_deg,
            {.unit = "deg", .min = -360.0, .max = 360.0, .doc = "heading of the base +x axis, clockwise from north"});
  }
};

}  // namespace rt
