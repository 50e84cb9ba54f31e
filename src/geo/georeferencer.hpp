// Base frame -> local metric map frame (ENU at the node) and WGS84.
//
// The base frame's origin is the configured WGS84 position (on the ground
// below the sensor); its +x axis points `heading_deg` clockwise from north.
// map_x/map_y are east/north [m] in a local tangent plane at that origin
// (GeographicLib::LocalCartesian), map_yaw is CCW from east, lat/lon are the
// WGS84 coordinates of the box centre's ground point.
#pragma once

#include <GeographicLib/LocalCartesian.hpp>

#include "core/object_list.hpp"
#include "geo/georef_config.hpp"

namespace rt {

class Georeferencer {
 public:
  explicit Georeferencer(const GeorefConfig& config);
  // Fills map_x, map_y, map_yaw, lat, lon of every object from its base-frame state.
  void apply(ObjectList& list) const noexcept;
  // One point: base (x, y) [m] -> east, north [m].
  void base_to_map(double x, double y, double& east, double& north) const noexcept;

 private:
  GeorefConfig config_;
  GeographicLib::LocalCartesian proj_;
  double sin_h_ = 0.0, cos_h_ = 1.0;  // of the heading
  double yaw_offset_ = 0.0;           // [rad] map_yaw = yaw + offset
};

}  // namespace rt
