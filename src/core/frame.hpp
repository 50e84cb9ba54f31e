// One lidar frame as it moves through the pipeline, with its time stamps.
#pragma once

#include <cstdint>

#include "core/point_cloud.hpp"

namespace rt {

// Where a frame's stamp came from.
enum class TimeSource : std::uint8_t {
  kSensor = 0,  // the sensor's own clock (PTP / GPS / internal), from the packets
  kHost = 1,    // host receive time (the sensor gave none, or it was unusable)
};

struct Frame {
  std::uint64_t seq = 0;              // assigned by the pipeline, strictly increasing
  std::uint32_t sensor_frame_id = 0;  // the sensor's own frame counter, if any
  std::int64_t stamp_ns = 0;          // time of the frame (first column) [ns, UNIX epoch]
  TimeSource time_source = TimeSource::kSensor;
  float completeness = 1.0F;             // fraction of expected packets/columns that arrived
  std::int64_t last_packet_host_ns = 0;  // host CLOCK_REALTIME when the last packet arrived [ns]
  std::int64_t ready_host_ns = 0;        // host CLOCK_REALTIME when the pipeline took the assembled frame [ns]
  PointCloud points;                     // in the sensor frame
};

}  // namespace rt
