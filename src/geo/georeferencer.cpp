#include "geo/georeferencer.hpp"

#include <cmath>

namespace rt {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

Georeferencer::Georeferencer(const GeorefConfig& config)
    : config_(config), proj_(config.latitude_deg, config.longitude_deg, config.altitude_m) {
  const double h = config.heading_deg * kPi / 180.0;
  sin_h_ = std::sin(h);
  cos_h_ = std::cos(h);
  // +x points h clockwise from north = (90° - h) counter-clockwise from east.
  yaw_offset_ = 0.5 * kPi - h;
}

void Georeferencer::base_to_map(double x, double y, double& east, double& north) const noexcept {
  // Unit vectors of the base axes in ENU: x = (sin h, cos h), y (left of x) = (-cos h, sin h).
  east = x * sin_h_ - y * cos_h_;
  north = x * cos_h_ + y * sin_h_;
}

void Georeferencer::apply(ObjectList& list) const noexcept {
  for (TrackedObject& o : list.objects) {
    base_to_map(o.state[0], o.state[1], o.map_x, o.map_y);
    o.map_yaw = std::remainder(o.state[4] + yaw_offset_, 2.0 * kPi);  // [-pi, pi]
    double h = 0.0;
    proj_.Reverse(o.map_x, o.map_y, 0.0, o.lat, o.lon, h);
  }
}

}  // namespace rt
