#include "ingest/sensor_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "ingest/hesai_decoder.hpp"
#include "ingest/ouster_metadata.hpp"
#include "ingest/velodyne_decoder.hpp"
#include "sim/simulated_stream.hpp"

namespace rt {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

SensorView ouster_view(const OusterMetadata& m, const std::string& from) {
  SensorView v = view_from_elevations(m.beam_altitude_deg, from + " beam_altitude_angles");
  if (m.columns_per_frame > 0) {
    v.horizontal_deg = 360.0 * m.window_columns() / m.columns_per_frame;
    v.horizontal_from = from + " column window [" + std::to_string(m.column_window[0]) + ", " +
                        std::to_string(m.column_window[1]) + "] of " + std::to_string(m.columns_per_frame) + " columns";
    // The window is the encoder's; each beam looks its beam_azimuth_angle
    // off it, so the rays of a window reach that far beyond its edges.
    if (v.horizontal_deg < 360.0 && !m.beam_azimuth_deg.empty()) {
      const auto [lo, hi] = std::minmax_element(m.beam_azimuth_deg.begin(), m.beam_azimuth_deg.end());
      const double spread = *hi - *lo;
      if (spread > 0.0) {
        v.horizontal_deg = std::min(360.0, v.horizontal_deg + spread);
        v.horizontal_from += ", plus the beams' azimuth spread of " + text(spread) + " deg";
      }
    }
  }
  return v;
}

// Velodyne and Hesai send a full turn; the decoder keeps source.fov_min_deg..fov_max_deg.
void spin_window(const SourceConfig& c, SensorView& v) {
  const double span = c.fov_max_deg - c.fov_min_deg;  // below fov_min: the window wraps through 0
  const double w = span >= 360.0 || span == 0.0 ? 360.0 : std::fmod(span + 360.0, 360.0);
  v.horizontal_deg = w;
  v.horizontal_from = w >= 360.0 ? "a full turn" : "source.fov_min_deg .. fov_max_deg";
}

}  // namespace

SensorView view_from_elevations(std::vector<double> el, std::string from) {
  SensorView v;
  el.erase(std::remove_if(el.begin(), el.end(), [](double e) { return !std::isfinite(e); }), el.end());
  if (el.empty()) return v;
  std::sort(el.begin(), el.end());
  v.from = std::move(from);
  v.beams = static_cast<int>(el.size());
  v.min_elevation_deg = el.front();
  v.max_elevation_deg = el.back();
  std::vector<double> gaps;
  for (std::size_t i = 1; i < el.size(); ++i)
    if (el[i] - el[i - 1] > 1e-6) gaps.push_back(el[i] - el[i - 1]);  // beams at one elevation (staggered) are no gap
  if (!gaps.empty()) {
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
    v.beam_spacing_deg = gaps[gaps.size() / 2];
  }
  return v;
}

SensorView sensor_view(const SourceConfig& c) {
  switch (c.type) {
    case SourceType::kPcd: return {};
    case SourceType::kSimulated: {
      const SimulatedStream sim = make_simulated_stream(c.scenario, false, false);
      return ouster_view(parse_ouster_metadata(sim.metadata_json, "<simulator metadata>"), "the simulator's Ouster metadata");
    }
    case SourceType::kUdp:
    case SourceType::kPcap: break;
  }
  if (c.metadata.empty()) return {};
  switch (c.family) {
    case SensorFamily::kOuster: return ouster_view(load_ouster_metadata(c.metadata), "Ouster metadata " + file_name(c.metadata));
    case SensorFamily::kVelodyne: {
      const VelodyneCalibration cal = load_velodyne_calibration(c.metadata);
      std::vector<double> el;
      for (const VelodyneLaser& l : cal.lasers) el.push_back(l.vert_correction * kRadToDeg);
      SensorView v = view_from_elevations(el, "Velodyne calibration " + file_name(c.metadata) + " vert_correction");
      spin_window(c, v);
      return v;
    }
    case SensorFamily::kHesai: {
      const HesaiCalibration cal = load_hesai_calibration(c.metadata);
      SensorView v = view_from_elevations(cal.elevation_deg, "Hesai angle file " + file_name(c.metadata) + " elevations");
      spin_window(c, v);
      return v;
    }
  }
  return {};
}

ResolvedView apply_sensor_view(const SensorView& view, const std::set<std::string>& given, PreprocessConfig& p) {
  ResolvedView r;
  const PreprocessConfig defaults;
  const double beam = view.beam_spacing_deg > 0.0 ? view.beam_spacing_deg : 0.0;
  auto resolve = [&](const char* name, double& value, double from_metadata, double default_value, bool metadata_known,
                     const std::string& metadata_origin, double tolerance) {
    const std::string key = std::string("preprocess.") + name;
    if (given.count(key) != 0) {
      r.keys.push_back({key, value, "config"});
      if (metadata_known && std::abs(value - from_metadata) > tolerance) {
        r.warnings.push_back(key + " " + text(value) + " disagrees with the sensor's " + text(from_metadata) + " (" +
                             metadata_origin + ") by more than one beam; the configured value is used");
      }
      return;
    }
    if (metadata_known) {
      value = from_metadata;
      r.keys.push_back({key, value, "metadata (" + metadata_origin + ")"});
    } else {
      value = default_value;
      r.keys.push_back({key, value, "default"});
    }
  };
  const bool known = view.known();
  resolve("min_elevation_deg", p.min_elevation_deg, view.min_elevation_deg, defaults.min_elevation_deg, known, view.from, beam);
  resolve("max_elevation_deg", p.max_elevation_deg, view.max_elevation_deg, defaults.max_elevation_deg, known, view.from, beam);
  const double spacing_tol = view.beams > 1 ? beam / (view.beams - 1) : beam;
  resolve("beam_spacing_deg", p.beam_spacing_deg, view.beam_spacing_deg, defaults.beam_spacing_deg,
          known && view.beam_spacing_deg > 0.0, view.from + ", median", spacing_tol);
  // The horizontal window: fov_deg is what the user keeps; it cannot be wider than what the sensor sends.
  const std::string fov_key = "preprocess.fov_deg";
  if (given.count(fov_key) != 0) {
    r.keys.push_back({fov_key, p.fov_deg, "config"});
    if (known && p.fov_deg > view.horizontal_deg + beam)
      r.warnings.push_back(fov_key + " " + text(p.fov_deg) + " is wider than the " + text(view.horizontal_deg) +
                           " deg the sensor sends (" + view.horizontal_from + "); the configured value is used");
  } else if (known && view.horizontal_deg < defaults.fov_deg) {
    p.fov_deg = view.horizontal_deg;
    r.keys.push_back({fov_key, p.fov_deg, "metadata (" + view.horizontal_from + ")"});
  } else {
    p.fov_deg = defaults.fov_deg;
    r.keys.push_back({fov_key, p.fov_deg,
                      known ? "default (the sensor sends " + text(view.horizontal_deg) + " deg: " + view.horizontal_from + ")"
                            : std::string("default")});
  }
  return r;
}

std::map<std::string, std::string> ResolvedView::notes() const {
  std::map<std::string, std::string> out;
  for (const ViewKey& k : keys) out[k.key] = "from " + k.origin;
  return out;
}

std::string ResolvedView::summary() const {
  std::string s;
  for (const ViewKey& k : keys) s += (s.empty() ? "" : "; ") + k.key + " " + text(k.value) + " from " + k.origin;
  return s;
}

}  // namespace rt
