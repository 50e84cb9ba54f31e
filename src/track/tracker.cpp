#include "track/tracker.hpp"

namespace rt {

// PLACEHOLDER (skeleton): no detection yet. The observer work replaces this.
Tracker::Tracker(const DetectionConfig& detection, const TrackingConfig& tracking)
    : detection_(detection), tracking_(tracking) {}

void Tracker::reconfigure(const DetectionConfig& detection, const TrackingConfig& tracking) {
  detection_ = detection;
  tracking_ = tracking;
}

void Tracker::reset() noexcept {}

void Tracker::step(const PointCloud& object_points, std::int64_t stamp_ns, ObjectList& out,
                   TrackerStats& stats) noexcept {
  (void)object_points;
  out.sensor_stamp_ns = stamp_ns;
  out.objects.clear();
  stats = {};
}

}  // namespace rt
