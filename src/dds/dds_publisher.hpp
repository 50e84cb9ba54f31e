// The node's DDS writers: object lists, diagnostics and (debug only) points.
// Conversion from the plain structs to the IDL types happens here, once.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "core/diagnostics.hpp"
#include "core/object_list.hpp"
#include "core/point_cloud.hpp"

struct roadside_TrackedObject;

namespace rt {

class DdsPublisher {
 public:
  // max_objects: the object-list buffer is sized once; longer lists are cut and counted.
  DdsPublisher(const DdsConfig& config, const std::string& node_id, std::size_t max_objects);
  ~DdsPublisher();
  DdsPublisher(const DdsPublisher&) = delete;
  DdsPublisher& operator=(const DdsPublisher&) = delete;

  // Writes one object list. publish_ns is stamped into the sample; latency_ms
  // is the frame's last packet -> this write. Returns false if the write failed.
  bool publish_objects(const ObjectList& list, std::int64_t publish_ns, double latency_ms) noexcept;
  bool publish_diagnostics(const DiagnosticsSnapshot& d) noexcept;
  // Only when config.publish_points; a no-op (false) otherwise.
  bool publish_points(const PointCloud& base_points, std::uint64_t frame_seq, std::int64_t stamp_ns) noexcept;

  std::uint64_t objects_truncated() const noexcept { return objects_truncated_; }
  std::uint64_t write_errors() const noexcept { return write_errors_; }

 private:
  dds_entity_t participant_ = 0;
  dds_entity_t objects_writer_ = 0;
  dds_entity_t diagnostics_writer_ = 0;
  dds_entity_t points_writer_ = 0;
  dds_instance_handle_t objects_instance_ = 0;  // registered once (see the constructor)
  dds_instance_handle_t diagnostics_instance_ = 0;
  dds_instance_handle_t points_instance_ = 0;
  std::string node_id_;
  std::vector<roadside_TrackedObject> objects_buf_;
  std::vector<float> points_buf_;
  std::uint64_t objects_truncated_ = 0;
  std::uint64_t write_errors_ = 0;
};

}  // namespace rt
