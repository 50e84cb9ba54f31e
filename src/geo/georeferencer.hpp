// Base frame -> local metric map frame (ENU at the node) and WGS84.
#pragma once

#include "core/object_list.hpp"
#include "geo/georef_config.hpp"

namespace rt {

class Georeferencer {
 public:
  explicit Georeferencer(const GeorefConfig& config);
  // Fills map_x, map_y, map_yaw, lat, lon of every object from its base-frame state.
  void apply(ObjectList& list) const noexcept;

 private:
  GeorefConfig config_;
};

}  // namespace rt
