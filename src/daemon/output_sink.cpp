#include "daemon/output_sink.hpp"

#include <spdlog/spdlog.h>

namespace rt {

DaemonOutput::DaemonOutput(const DaemonConfig& config)
    : node_id_(config.node.id), publish_points_(config.dds.publish_points), dds_(config.dds, config.node.id, 1024, config.log.rate_limit_s) {
  if (!config.output.jsonl.empty()) {
    recorder_ = std::make_unique<JsonlRecorder>(config.output.jsonl);
    spdlog::info("recording object lists to {}", config.output.jsonl);
  }
  if (publish_points_) spdlog::warn("dds.publish_points is on: raw points leave the node (debug only)");
}

void DaemonOutput::publish_objects(const ObjectList& list, const PointCloud& base_points,
                                   const FrameTiming& timing) noexcept {
  const std::int64_t now = realtime_ns();
  const double latency_ms = static_cast<double>(now - timing.reference_ns) * 1e-6;
  dds_.publish_objects(list, now, latency_ms);
  if (publish_points_) dds_.publish_points(base_points, list.frame_seq, list.sensor_stamp_ns);
  if (recorder_ && recorder_->ok() && !recorder_->write(list, node_id_, latency_ms)) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    recording_error_ = recorder_->error();
    spdlog::error("{}; tracking goes on", recording_error_);
  }
}

void DaemonOutput::publish_diagnostics(const DiagnosticsSnapshot& diagnostics) noexcept {
  dds_.publish_diagnostics(diagnostics);
}

std::string DaemonOutput::recording_error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return recording_error_;
}

}  // namespace rt
