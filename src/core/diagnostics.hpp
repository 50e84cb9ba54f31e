// A snapshot of the node's health, assembled by the pipeline once per period
// and converted to the DDS Diagnostics type at the edge.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/ingest_types.hpp"
#include "core/background_status.hpp"

namespace rt {

enum class SensorState : std::uint8_t { kOk = 0, kNoData, kStale, kDegraded };

inline const char* sensor_state_name(SensorState s) noexcept {
  switch (s) {
    case SensorState::kOk: return "ok";
    case SensorState::kNoData: return "no_data";
    case SensorState::kStale: return "stale";
    case SensorState::kDegraded: return "degraded";
  }
  return "unknown";
}

// The named cases of the observer's measurement model (docs/observer.md):
// each is counted, since start, in the diagnostics' measurement_cases.
enum class MeasurementCase : std::uint8_t { kPersonGroup = 0, kBackgroundHeld, kClassLength, kCount };
inline constexpr std::size_t kNumMeasurementCases = static_cast<std::size_t>(MeasurementCase::kCount);
inline const char* measurement_case_name(MeasurementCase c) noexcept {
  switch (c) {
    case MeasurementCase::kPersonGroup: return "person_group";
    case MeasurementCase::kBackgroundHeld: return "background_held";
    case MeasurementCase::kClassLength: return "class_length";
    case MeasurementCase::kCount: break;
  }
  return "unknown";
}

struct LatencySummary {
  double last_ms = 0.0;
  double mean_ms = 0.0;
  double p99_ms = 0.0;
};

enum class Stage : std::uint8_t { kPreprocess = 0, kTrack, kPublish, kCount };
inline constexpr std::size_t kNumStages = static_cast<std::size_t>(Stage::kCount);
inline const char* stage_name(Stage s) noexcept {
  switch (s) {
    case Stage::kPreprocess: return "preprocess";
    case Stage::kTrack: return "track";
    case Stage::kPublish: return "publish";
    case Stage::kCount: break;
  }
  return "unknown";
}

struct DiagnosticsSnapshot {
  std::int64_t stamp_ns = 0;
  SensorState sensor_state = SensorState::kNoData;
  std::string sensor_detail;
  std::uint64_t packets_received = 0;
  std::uint64_t packets_dropped = 0;
  std::array<std::uint64_t, kNumRefusalReasons> refused{};
  std::uint64_t frames_assembled = 0;
  std::uint64_t frames_incomplete = 0;
  std::uint64_t frames_processed = 0;
  std::uint64_t frames_shed = 0;
  std::uint64_t deadline_misses = 0;
  double deadline_ms = 100.0;
  std::array<LatencySummary, kNumStages> stages{};
  LatencySummary end_to_end;
  std::uint32_t points_input = 0;
  std::uint32_t points_after_range = 0;
  std::uint32_t points_after_ground = 0;
  std::uint32_t points_after_static = 0;
  std::uint32_t points_after_background = 0;
  std::uint32_t points_after_voxel = 0;
  BackgroundStatus background;      // the learned static background
  std::string lanes_state = "off";  // the learned lanes: off, learning, ready
  std::uint32_t lanes_learned_cells = 0;
  std::uint64_t lanes_votes = 0;
  std::uint32_t clusters = 0;
  std::uint32_t tracks = 0;
  std::uint32_t tracks_confirmed = 0;  // of tracks: confirmed, the others tentative
  double cpu_percent = 0.0;
  std::uint64_t rss_bytes = 0;
  double uptime_s = 0.0;
  std::string version;
  std::string config_hash;
  std::string recording_error;
  std::array<std::uint64_t, kNumMeasurementCases> measurement_cases{};  // since start

  std::uint64_t refused_total() const noexcept {
    std::uint64_t n = 0;
    for (auto r : refused) n += r;
    return n;
  }
};

}  // namespace rt
