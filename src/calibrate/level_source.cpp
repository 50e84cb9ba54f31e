#include "calibrate/level_source.hpp"

#include <chrono>

namespace rt::calibrate {

LevelResult level_source(FrameSource& source, const GroundFitOptions& options, const LevelLimits& limits) {
  GroundLeveller lev(options);
  Frame frame;
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t first_stamp = 0;
  bool any = false;
  for (;;) {
    if (limits.max_frames > 0 && lev.frames() >= limits.max_frames) break;
    if (limits.wall_seconds > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= limits.wall_seconds) {
      break;
    }
    const auto st = source.next(frame, std::chrono::milliseconds(200));
    if (st == SourceStatus::kEnd) break;
    if (st != SourceStatus::kFrame) continue;
    if (!any) first_stamp = frame.stamp_ns;
    any = true;
    if (limits.sensor_seconds > 0 && static_cast<double>(frame.stamp_ns - first_stamp) * 1e-9 >= limits.sensor_seconds) break;
    lev.add_frame(frame.points);
  }
  return lev.result();
}

}  // namespace rt::calibrate
