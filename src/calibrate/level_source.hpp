// Levelling from a frame source (capture, PCD folder, live sensor, simulator):
// the loop that roadside-calibrate and the daemon's mounting.auto share.
#pragma once

#include <cstddef>

#include "calibrate/ground_fit.hpp"
#include "core/ingest_types.hpp"

namespace rt::calibrate {

struct LevelLimits {
  double sensor_seconds = 0.0;  // stop once the frames span this much sensor time (0 = no limit)
  double wall_seconds = 0.0;    // stop after this much wall time (0 = no limit): a live source without data
  std::size_t max_frames = 0;   // stop after this many frames (0 = no limit)
};

// Reads frames until the source ends or a limit is reached, fitting each.
LevelResult level_source(FrameSource& source, const GroundFitOptions& options, const LevelLimits& limits);

}  // namespace rt::calibrate
