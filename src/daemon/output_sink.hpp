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
#include "record/jsonl_writer.hpp"

namespace rt {

class DaemonOutput final : public OutputSink {
 public:
  // Throws std::runtime_error if DDS cannot start or the recording cannot be opened.
  explicit DaemonOutput(const DaemonConfig& config);
  // Writes the object lists still queued for the recording, and says how many were recorded.
  ~DaemonOutput() override;
  DaemonOutput(const DaemonOutput&) = delete;
  DaemonOutput& operator=(const DaemonOutput&) = delete;

  void publish_objects(const ObjectList& list, const PointCloud& base_points, const FrameTiming& timing) noexcept override;
  void publish_diagnostics(const DiagnosticsSnapshot& diagnostics) noexcept override;
  void publish_traffic(const TrafficMeasures& traffic) noexcept override;
  std::string recording_error() const override;
  // log.rate_limit_s, a live key: how often a refused DDS reader is logged per topic.
  void set_log_period(double seconds) noexcept {
    dds_.set_log_period(seconds);
    log_period_s_ = seconds;
  }

 private:
  std::string node_id_;
  bool publish_points_;
  DdsPublisher dds_;
  // The object-list recording, formatted and written on a thread of its own.
  std::unique_ptr<JsonlWriterThread> recorder_;
  std::string recording_path_;
  std::uint64_t recording_waits_logged_ = 0;
  std::int64_t recording_waits_log_ns_ = 0;  // steady clock of the last "behind" warning
  double log_period_s_ = 5.0;
  std::unique_ptr<JsonlRecorder> traffic_recorder_;  // beside recorder_ (traffic on)
  const char* traffic_frame_ = "base";
  std::uint64_t event_seq_ = 0;
  std::string traffic_lines_;
  void recording_failed(const std::string& error) noexcept;
  bool recording_error_logged_ = false;
  mutable std::mutex error_mutex_;
  std::string recording_error_;
};

}  // namespace rt
