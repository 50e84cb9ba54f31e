#include "daemon/output_sink.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

namespace rt {
namespace {

// Queued object lists of the recording: 1.6 s of a 10 Hz sensor.
constexpr std::size_t kRecordingSlots = 16;

std::int64_t steady_now_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

DaemonOutput::DaemonOutput(const DaemonConfig& config)
    : node_id_(config.node.id),
      publish_points_(config.dds.publish_points),
      dds_(config.dds, config.node.id, 1024, config.log.rate_limit_s, config.traffic.enabled()),
      log_period_s_(config.log.rate_limit_s),
      traffic_frame_(config.traffic.frame == TrafficFrame::kMap ? "map" : "base") {
  if (!config.output.jsonl.empty()) {
    recorder_ = std::make_unique<JsonlWriterThread>(config.output.jsonl, config.node.id, kRecordingSlots,
                                                    static_cast<std::size_t>(std::max(config.tracking.max_tracks, 1)));
    recording_path_ = config.output.jsonl;
    spdlog::info("recording object lists to {} (on a writer thread, {} lists queued at most)", config.output.jsonl,
                 kRecordingSlots);
    if (config.traffic.enabled()) {
      const std::string path = traffic_recording_path(config.output.jsonl);
      traffic_recorder_ = std::make_unique<JsonlRecorder>(path);
      spdlog::info("recording traffic statistics and events to {}", path);
    }
  }
  traffic_lines_.reserve(1 << 16);
  if (publish_points_) spdlog::warn("dds.publish_points is on: raw points leave the node (debug only)");
}

void DaemonOutput::publish_objects(const ObjectList& list, const PointCloud& base_points, const FrameTiming& timing) noexcept {
  const std::int64_t now = realtime_ns();
  const double latency_ms = static_cast<double>(now - timing.reference_ns) * 1e-6;
  dds_.publish_objects(list, now, latency_ms);
  if (publish_points_) dds_.publish_points(base_points, list.frame_seq, list.sensor_stamp_ns);
  if (recorder_ && !recording_error_logged_) {
    if (!recorder_->submit(list, latency_ms)) {
      recording_error_logged_ = true;
      recording_failed(recorder_->error());
      return;
    }
    // The writer fell behind: the tracking thread waited for a free buffer.
    const std::uint64_t waits = recorder_->waits();
    if (waits != recording_waits_logged_) {
      const std::int64_t t = steady_now_ns();
      if (recording_waits_log_ns_ == 0 || static_cast<double>(t - recording_waits_log_ns_) * 1e-9 >= log_period_s_) {
        spdlog::warn("recording {} behind: the tracking thread waited for the writer {} times so far", recording_path_, waits);
        recording_waits_logged_ = waits;
        recording_waits_log_ns_ = t;
      }
    }
  }
}

DaemonOutput::~DaemonOutput() {
  if (!recorder_) return;
  try {
    recorder_->drain();  // writes what is still queued
    spdlog::info("recording {}: {} object lists written; the tracking thread waited for the writer {} times", recording_path_,
                 recorder_->lines(), recorder_->waits());
  } catch (const std::exception&) {
    // The destructor below still writes what is queued.
  }
  recorder_.reset();
}

void DaemonOutput::recording_failed(const std::string& error) noexcept {
  std::lock_guard<std::mutex> lock(error_mutex_);
  recording_error_ = error;
  spdlog::error("{}; tracking goes on", recording_error_);
}

void DaemonOutput::publish_traffic(const TrafficMeasures& traffic) noexcept {
  // Events first: they are the urgent part.
  for (const TrafficEvent& e : traffic.events()) {
    ++event_seq_;
    dds_.publish_event(e, traffic_frame_);
    spdlog::info("traffic event {}: tracks {} and {}, value {:.2f}, zone '{}'", event_name(e.kind), e.a.id, e.has_b ? e.b.id : 0U,
                 e.value, e.zone_name);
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
    if (!traffic_recorder_->write_text(traffic_lines_)) recording_failed(traffic_recorder_->error());
  }
}

void DaemonOutput::publish_diagnostics(const DiagnosticsSnapshot& diagnostics) noexcept { dds_.publish_diagnostics(diagnostics); }

std::string DaemonOutput::recording_error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return recording_error_;
}

}  // namespace rt
