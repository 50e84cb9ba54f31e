// The tracking stage: object points in the base frame -> tracked object list.
// Paper, figure "overview": predict -> detect (cluster, merge, fit) ->
// associate -> update (state, dimension, existence, class) -> initiate -> delete.
#pragma once

#include <cstdint>

#include "core/object_list.hpp"
#include "core/point_cloud.hpp"
#include "detect/detection_config.hpp"
#include "track/tracking_config.hpp"

namespace rt {

struct TrackerStats {
  std::uint32_t clusters = 0;
  std::uint32_t detections = 0;
  std::uint32_t tracks = 0;
  std::uint32_t births = 0;
  std::uint32_t deletions = 0;
};

class Tracker {
 public:
  Tracker(const DetectionConfig& detection, const TrackingConfig& tracking);
  void reconfigure(const DetectionConfig& detection, const TrackingConfig& tracking);
  // Drops every track (used when sensor time jumps).
  void reset() noexcept;
  // Processes one frame stamped `stamp_ns` [ns]; fills out.objects (base frame fields).
  void step(const PointCloud& object_points, std::int64_t stamp_ns, ObjectList& out,
            TrackerStats& stats) noexcept;

 private:
  DetectionConfig detection_;
  TrackingConfig tracking_;
};

}  // namespace rt
