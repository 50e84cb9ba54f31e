#include "daemon/output_sink.hpp"

#include <spdlog/spdlog.h>

namespace rt {

DaemonOutput::DaemonOutput(const DaemonConfig& config)
    : node_id_(config.node.id),
      publish_points_(config.dds.publish_points),
      dds_(config.dds, config.node.id, 1024, config.log.rate_limit_s, config.traffic.enabled()),
      traffic_frame_(config.traffic.frame == TrafficFrame::kMap ? "map" : "base") {
  if (!config.output.jsonl.empty()) {
    recorder_ = std::make_unique<JsonlRecorder>(config.output.jsonl);
    spdlog::info("recording object lists to {}", config.output.jsonl);
    if (config.traffic.enabled()) {
      const std::string path = traffic_recording_path(config.output.jsonl);
      traffic_recorder_ = std::make_unique<JsonlRecorder>(path);
      spdlog::info("recording traffic statistics and events to {}", path);
    }
  }
  traffic_lines_.reserve(1 << 16);
  if (publish_points_) spdlog::warn("dds.publish_points is on: raw points leave the node (debug only)");
}

void DaemonOutput::publish_objects(const ObjectList& list, const PointCloud& base_points,
                                   const FrameTiming& timing) noexcept {
  const std::int64_t now = realtime_ns();
  const double latency_ms = static_cast<double>(now - timing.reference_ns) * 1e-6;
  dds_.publish_objects(list, now, latency_ms);
  if (publish_points_) dds_.publish_points(base_points, list.frame_seq, list.sensor_stamp_ns);
  if (recorder_ && recorder_->ok() && !recorder_->write(list, node_id_, latency_ms)) recording_failed(*recorder_);
}

void DaemonOutput::recording_failed(const JsonlRecorder& r) noexcept {
  std::lock_guard<std::mutex> lock(error_mutex_);
  recording_error_ = r.error();
  spdlog::error("{}; tracking goes on", recording_error_);
}

void DaemonOutput::publish_traffic(const TrafficMeasures& traffic) noexcept {
  // Events first: they are the urgent part.
  for (const TrafficEvent& e : traffic.events()) {
    ++event_seq_;
    dds_.publish_event(e, traffic_frame_);
    spdlog::info("traffic event {}: tracks {} and {}, value {:.2f}, zone '{}'", event_name(e.kind), e.a.id,
                 e.has_b ? e.b.id : 0U, e.value, e.zone_name);
  }
  for (const ZoneStats& s : traffic.stats()) dds_.publish_zone_stats(s, traffic_frame_);
  if (traffic_recorder_ && traffic_recorder_->ok()) {
    traffic_lines_.clear();
    std::uint64_t seq = event_seq_ - traffic.events().size();
    try {
      for (const TrafficEvent& e : traffic.events()) append_event_json(e, ++seq, node_id_, traffic_frame_, traffic_lines_);
      for (const ZoneStats& s : traffic.stats()) append_zone_stats_json(s, node_id_, traffic_frame_, traffic_lines_);
    } catch (const std::exception&) {
      return;  // out of memory for a line: this frame's traffic is not recorded
    }
    if (!traffic_recorder_->write_text(traffic_lines_)) recording_failed(*traffic_recorder_);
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
