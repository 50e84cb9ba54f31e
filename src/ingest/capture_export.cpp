#include "ingest/capture_export.hpp"

#include <cstdio>
#include <filesystem>

#include "ingest/frame_source_factory.hpp"
#include "ingest/pcd_io.hpp"

namespace rt {

ExportResult export_frames_to_pcd(const SourceConfig& source, const ExportOptions& options) {
  std::filesystem::create_directories(options.out_dir);
  auto src = make_frame_source(source);
  ExportResult r;
  r.description = src->describe();
  const bool to_base = options.mounting.has_value();
  const RigidTransform tf = to_base ? sensor_to_base(*options.mounting) : RigidTransform{};
  Frame f;
  f.points.reserve(src->max_points_per_frame());
  for (;;) {
    const SourceStatus st = src->next(f, std::chrono::milliseconds(1000));
    if (st == SourceStatus::kEnd) break;
    if (st != SourceStatus::kFrame) continue;
    if (to_base) {
      for (std::size_t i = 0; i < f.points.size(); ++i) {
        const auto p = tf.apply(f.points.x[i], f.points.y[i], f.points.z[i]);
        f.points.x[i] = static_cast<float>(p[0]);
        f.points.y[i] = static_cast<float>(p[1]);
        f.points.z[i] = static_cast<float>(p[2]);
      }
    }
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06zu_%010u.pcd", r.frames, f.sensor_frame_id);
    write_pcd((std::filesystem::path(options.out_dir) / name).string(), f.points);
    ++r.frames;
    r.points += f.points.size();
    if (f.completeness < 1.0F) ++r.incomplete;
    if (options.max_frames != 0 && r.frames >= options.max_frames) break;
  }
  const auto& c = src->counters();
  r.packets = c.packets_received.load();
  r.refused = c.refused_total();
  r.dropped = c.packets_dropped.load();
  return r;
}

}  // namespace rt
