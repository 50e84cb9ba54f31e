// The daemon's OutputSink: DDS publication, the optional JSON-lines recording
// and (debug only) raw points.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "config/daemon_config.hpp"
#include "dds/dds_publisher.hpp"
#include "pipeline/pipeline.hpp"
#include "record/jsonl.hpp"

namespace rt {

class DaemonOutput final : public OutputSink {
 public:
  // Throws std::runtime_error if DDS cannot start or the recording cannot be opened.
  explicit DaemonOutput(const DaemonConfig& config);

  void publish_objects(const ObjectList& list, const PointCloud& base_points,
                       const FrameTiming& timing) noexcept override;
  void publish_diagnostics(const DiagnosticsSnapshot& diagnostics) noexcept override;
  void publish_traffic(const TrafficMeasures& traffic) noexcept override;
  std::string recording_error() const override;
  // log.rate_limit_s, a live key: how often a refused DDS reader is logged per topic.
  void set_log_period(double seconds) noexcept { dds_.set_log_period(seconds); }

 private:
  std::string node_id_;
  bool publish_points_;
  DdsPublisher dds_;
  std::unique_ptr<JsonlRecorder> recorder_;
  std::unique_ptr<JsonlRecorder> traffic_recorder_;  // beside recorder_ (traffic on)
  const char* traffic_frame_ = "base";
  std::uint64_t event_seq_ = 0;
  std::string traffic_lines_;
  void recording_failed(const JsonlRecorder& r) noexcept;
  bool recording_error_logged_ = false;
  mutable std::mutex error_mutex_;
  std::string recording_error_;
};

}  // namespace rt
