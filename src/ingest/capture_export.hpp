// A capture (or any configured source) -> one PCD file per assembled frame,
// in the sensor frame or, given a mounting pose, in the base frame. The code
// path of the roadside-decode tool and of its tests.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/mounting.hpp"
#include "ingest/source_config.hpp"

namespace rt {

struct ExportOptions {
  std::string out_dir;                     // created if missing
  std::optional<MountingConfig> mounting;  // set = write base-frame points (rt::sensor_to_base)
  std::size_t max_frames = 0;              // 0 = all
};

struct ExportResult {
  std::size_t frames = 0, incomplete = 0, points = 0;
  std::uint64_t packets = 0, refused = 0, dropped = 0;
  std::string description;
};

// Throws std::runtime_error on a bad metadata/calibration/capture or I/O error.
ExportResult export_frames_to_pcd(const SourceConfig& source, const ExportOptions& options);

}  // namespace rt
