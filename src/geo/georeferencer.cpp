#include "geo/georeferencer.hpp"

namespace rt {

// PLACEHOLDER (skeleton): the observer work implements this with GeographicLib.
Georeferencer::Georeferencer(const GeorefConfig& config) : config_(config) {}

void Georeferencer::apply(ObjectList& list) const noexcept {
  for (auto& o : list.objects) {
    o.lat = config_.latitude_deg;
    o.lon = config_.longitude_deg;
  }
}

}  // namespace rt
