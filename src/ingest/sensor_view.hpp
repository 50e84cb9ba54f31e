// The sensor's view from its own metadata or calibration: the vertical field
// of view (lowest and highest beam), the spacing of its beams and the
// horizontal window it sends, for every family (Ouster metadata JSON:
// beam_altitude_angles and the column window; Velodyne calibration YAML:
// vert_correction per laser; Hesai angle-correction CSV: elevation per
// channel; the simulator: its Ouster metadata). The preprocess keys of the
// view stay as overrides (apply_sensor_view).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "ingest/source_config.hpp"
#include "preprocess/preprocess_config.hpp"

namespace rt {

struct SensorView {
  std::string from;  // what the values come from, e.g. "Ouster metadata OS-1-128.json"; empty = unknown
  double min_elevation_deg = 0.0;
  double max_elevation_deg = 0.0;
  double beam_spacing_deg = 0.0;  // median angle between adjacent beams
  int beams = 0;
  double horizontal_deg = 360.0;  // azimuth width the sensor's rays span (an Ouster window plus its beams' azimuth spread)
  std::string horizontal_from;    // what the horizontal window comes from
  bool known() const noexcept { return !from.empty(); }
};

// The view of the configured source. A PCD folder has no metadata: unknown.
// Throws std::runtime_error naming the file when the metadata cannot be read.
SensorView sensor_view(const SourceConfig& source);
// The view from beam elevations [deg] (any order), for the parsers above.
SensorView view_from_elevations(std::vector<double> elevations_deg, std::string from);

// One view key after apply_sensor_view: its value in use and where it came from.
struct ViewKey {
  std::string key;  // e.g. "preprocess.min_elevation_deg"
  double value = 0.0;
  std::string origin;  // "metadata (...)", "config" or "default"
};
struct ResolvedView {
  std::vector<ViewKey> keys;
  // A configured value that disagrees with the metadata by more than one beam.
  std::vector<std::string> warnings;
  // "key -> origin" for dump_config's notes (--print-config).
  std::map<std::string, std::string> notes() const;
  // One line for the log: every view key, its value and origin.
  std::string summary() const;
};

// Fills the view keys of `p` that the configuration leaves open (not in
// `given`, DaemonConfig::given) from the sensor's view; a given key is kept
// and compared with the metadata:
//   - min/max_elevation_deg: more than one beam spacing off;
//   - beam_spacing_deg: off by enough to place the outermost beam more than
//     one beam away (|configured - metadata| x (beams - 1) > metadata spacing);
//   - fov_deg: wider than the horizontal window the sensor sends (by more
//     than one beam spacing). Left open, fov_deg is narrowed to that window.
ResolvedView apply_sensor_view(const SensorView& view, const std::set<std::string>& given, PreprocessConfig& p);

}  // namespace rt
