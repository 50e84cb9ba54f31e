#include "sim/sensor_model.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rt::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;

// The window: 120 deg of encoder angle centred on the sensor's +x axis. With the
// Ouster default lidar_to_sensor_transform (180 deg about z) sensor +x is lidar -x,
// encoder angle pi, i.e. measurement id N/2; +-60 deg is N/2 -+ N/6. 360 deg:
// every column, 0 to N - 1.
void set_window(SensorModel& m, double window_deg) {
  if (window_deg >= 360.0) {
    m.window_first = 0;
    m.window_last = m.columns_per_frame - 1;
    return;
  }
  const double n = m.columns_per_frame;
  m.window_first = static_cast<int>(std::floor(n / 2.0 - n / 6.0 + 1e-9));
  m.window_last = static_cast<int>(std::floor(n / 2.0 + n / 6.0 + 1e-9));
}

struct OusterPreset {
  const char* name;
  const char* prod_line;
  int beams;
  double vertical_fov_deg;  // uniform beams from +fov/2 down to -fov/2
  double origin_to_beam_mm;
};
constexpr std::array<OusterPreset, 6> kOusterPresets{{
    {"os1-32", "OS-1-32", 32, 45.0, 15.806},
    {"os1-64", "OS-1-64", 64, 45.0, 15.806},
    {"os1-128", "OS-1-128", 128, 45.0, 15.806},
    {"os0-32", "OS-0-32", 32, 90.0, 27.67},
    {"os0-64", "OS-0-64", 64, 90.0, 27.67},
    {"os0-128", "OS-0-128", 128, 90.0, 27.67},
}};

const OusterPreset* find_ouster(const std::string& name) noexcept {
  for (const auto& p : kOusterPresets) {
    if (name == p.name) return &p;
  }
  return nullptr;
}

// Ouster lidar modes: 512x10, 512x20, 1024x10, 1024x20, 2048x10.
int ouster_columns(const SensorSpec& spec) {
  const bool fast = spec.frame_rate_hz > 15.0;
  if (spec.columns == 0) return fast ? 512 : 1024;
  if (spec.columns != 512 && spec.columns != 1024 && spec.columns != 2048) {
    throw std::runtime_error("sensor columns " + std::to_string(spec.columns) + ": expected 512, 1024 or 2048");
  }
  if (spec.columns == 2048 && fast) throw std::runtime_error("sensor columns 2048: Ouster's 2048 mode runs at 10 Hz only");
  return spec.columns;
}
}  // namespace

std::int64_t SensorModel::frame_period_ns() const noexcept {
  return static_cast<std::int64_t>(std::llround(1e9 / frame_rate_hz));
}

std::int64_t SensorModel::column_offset_ns(int measurement_id) const noexcept {
  return frame_period_ns() * measurement_id / columns_per_frame;
}

double SensorModel::encoder_angle(int measurement_id) const noexcept {
  return 2.0 * kPi * (1.0 - static_cast<double>(measurement_id) / columns_per_frame);
}

bool is_sensor_preset(const std::string& name) noexcept { return name == "e1r" || find_ouster(name) != nullptr; }

std::string sensor_preset_names() {
  std::string names = "e1r";
  for (const auto& p : kOusterPresets) names += std::string(", ") + p.name;
  return names;
}

SensorModel make_sensor_model(const SensorSpec& spec) {
  SensorModel m;
  m.preset = spec.preset;
  if (const OusterPreset* o = find_ouster(spec.preset)) {
    // A spinning Ouster: uniform beams over its vertical field of view, the
    // staggered azimuth offsets of the beams (four offsets repeating).
    if (spec.window_deg != 120.0 && spec.window_deg != 360.0) {
      throw std::runtime_error("sensor window_deg " + std::to_string(spec.window_deg) + ": expected 120 or 360");
    }
    m.prod_line = o->prod_line;
    m.pixels_per_column = o->beams;
    m.columns_per_frame = ouster_columns(spec);
    m.origin_to_beam_mm = o->origin_to_beam_mm;
    constexpr std::array<double, 4> kAz{4.2, 1.4, -1.4, -4.2};
    const double half = o->vertical_fov_deg / 2.0;
    for (int b = 0; b < m.pixels_per_column; ++b) {
      m.altitude_deg.push_back(half - o->vertical_fov_deg * b / (m.pixels_per_column - 1));
      m.azimuth_deg.push_back(kAz[static_cast<std::size_t>(b % 4)]);
      // Destagger shift: the column offset of the beam's azimuth relative to the smallest one.
      m.pixel_shift_by_row.push_back(
          static_cast<int>(std::lround((kAz[static_cast<std::size_t>(b % 4)] - kAz[3]) * m.columns_per_frame / 360.0)));
    }
  } else if (spec.preset == "e1r") {
    // RoboSense E1R class: 120 x 90 deg, about 26k points a frame. Expressed as
    // an Ouster stream: 128 beams from +45 to -45 deg, 624 columns a turn of which
    // the 120 deg window holds 209 (26,752 pixels), no azimuth stagger.
    if (spec.window_deg != 120.0)
      throw std::runtime_error("sensor preset e1r: a 120 deg directional sensor (window_deg 120 only)");
    if (spec.columns != 0) throw std::runtime_error("sensor preset e1r: its columns are fixed (no columns key)");
    m.prod_line = "E1R-SIM";
    m.pixels_per_column = 128;
    m.columns_per_frame = 624;
    m.origin_to_beam_mm = 0.0;
    for (int b = 0; b < m.pixels_per_column; ++b) {
      m.altitude_deg.push_back(45.0 - 90.0 * b / (m.pixels_per_column - 1));
      m.azimuth_deg.push_back(0.0);
      m.pixel_shift_by_row.push_back(0);
    }
  } else {
    throw std::runtime_error("unknown sensor preset '" + spec.preset + "' (expected one of " + sensor_preset_names() + ")");
  }
  m.frame_rate_hz = spec.frame_rate_hz;
  m.lidar_mode = std::to_string(m.columns_per_frame) + "x" + std::to_string(static_cast<int>(std::lround(spec.frame_rate_hz)));
  m.max_range_m = spec.max_range_m;
  m.min_range_m = spec.min_range_m;
  m.profile = spec.profile;
  m.serial = spec.serial & 0xFFFFFFFFFFULL;
  m.init_id = spec.init_id & 0xFFFFFFU;
  set_window(m, spec.window_deg);
  return m;
}

Ray pixel_ray_sensor(const SensorModel& m, int measurement_id, int beam) noexcept {
  const double te = m.encoder_angle(measurement_id);
  const double ta = -2.0 * kPi * m.azimuth_deg[static_cast<std::size_t>(beam)] / 360.0;
  const double phi = 2.0 * kPi * m.altitude_deg[static_cast<std::size_t>(beam)] / 360.0;
  const double n = m.origin_to_beam_mm;
  // Lidar frame [mm]: origin at the beam origin, unit direction.
  const std::array<double, 3> o{n * std::cos(te), n * std::sin(te), 0.0};
  const std::array<double, 3> d{std::cos(te + ta) * std::cos(phi), std::sin(te + ta) * std::cos(phi), std::sin(phi)};
  const auto& t = m.lidar_to_sensor;
  Ray r{};
  for (int i = 0; i < 3; ++i) {
    const auto row = static_cast<std::size_t>(i) * 4;
    r.origin[static_cast<std::size_t>(i)] = (t[row] * o[0] + t[row + 1] * o[1] + t[row + 2] * o[2] + t[row + 3]) * 1e-3;
    r.dir[static_cast<std::size_t>(i)] = t[row] * d[0] + t[row + 1] * d[1] + t[row + 2] * d[2];
  }
  return r;
}

std::array<double, 3> ouster_xyz_sensor(const SensorModel& m, int measurement_id, int beam, std::uint32_t range_mm) noexcept {
  const double te = m.encoder_angle(measurement_id);
  const double ta = -2.0 * kPi * m.azimuth_deg[static_cast<std::size_t>(beam)] / 360.0;
  const double phi = 2.0 * kPi * m.altitude_deg[static_cast<std::size_t>(beam)] / 360.0;
  const double n = m.origin_to_beam_mm;
  const double r = static_cast<double>(range_mm);
  const double x = (r - n) * std::cos(te + ta) * std::cos(phi) + n * std::cos(te);
  const double y = (r - n) * std::sin(te + ta) * std::cos(phi) + n * std::sin(te);
  const double z = (r - n) * std::sin(phi);
  const auto& t = m.lidar_to_sensor;
  return {(t[0] * x + t[1] * y + t[2] * z + t[3]) * 1e-3, (t[4] * x + t[5] * y + t[6] * z + t[7]) * 1e-3,
          (t[8] * x + t[9] * y + t[10] * z + t[11]) * 1e-3};
}

std::string metadata_json(const SensorModel& m) {
  using nlohmann::json;
  const std::string profile = m.profile == UdpProfile::kLegacy ? "LEGACY" : "RNG19_RFL8_SIG16_NIR16";
  json j;
  j["sensor_info"] = {
      {"build_date", "2024-01-01T00:00:00Z"}, {"build_rev", "v2.5.3"},    {"image_rev", "roadside-sim"},
      {"initialization_id", m.init_id},       {"prod_line", m.prod_line}, {"prod_pn", "840-000000-SIM"},
      {"prod_sn", std::to_string(m.serial)},  {"status", "RUNNING"},
  };
  json beam_to_lidar = json::array({1, 0, 0, m.origin_to_beam_mm, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  j["beam_intrinsics"] = {
      {"beam_altitude_angles", m.altitude_deg},
      {"beam_azimuth_angles", m.azimuth_deg},
      {"lidar_origin_to_beam_origin_mm", m.origin_to_beam_mm},
      {"beam_to_lidar_transform", beam_to_lidar},
  };
  j["lidar_intrinsics"] = {{"lidar_to_sensor_transform", m.lidar_to_sensor}};
  j["imu_intrinsics"] = {{"imu_to_sensor_transform", json::array({1, 0, 0, 6.253, 0, 1, 0, -11.775, 0, 0, 1, 7.645, 0, 0, 0, 1})}};
  j["lidar_data_format"] = {
      {"columns_per_frame", m.columns_per_frame},
      {"columns_per_packet", m.columns_per_packet},
      {"column_window", json::array({m.window_first, m.window_last})},
      {"pixels_per_column", m.pixels_per_column},
      {"pixel_shift_by_row", m.pixel_shift_by_row},
      {"udp_profile_lidar", profile},
      {"udp_profile_imu", "LEGACY"},
      {"fps", static_cast<int>(std::lround(m.frame_rate_hz))},
  };
  // The azimuth window in the sensor's configuration [millidegrees of encoder
  // count]: measurement id m sits at m * 360 / N degrees.
  const auto mdeg = [&](int id) { return static_cast<int>(std::lround(id * 360000.0 / m.columns_per_frame)); };
  j["config_params"] = {
      {"udp_port_lidar", m.udp_port_lidar},
      {"udp_port_imu", m.udp_port_imu},
      {"udp_dest", "127.0.0.1"},
      {"lidar_mode", m.lidar_mode},
      {"azimuth_window", json::array({mdeg(m.window_first), mdeg(m.window_last)})},
      {"udp_profile_lidar", profile},
      {"udp_profile_imu", "LEGACY"},
      {"columns_per_packet", m.columns_per_packet},
      {"timestamp_mode", "TIME_FROM_PTP_1588"},
      {"operating_mode", "NORMAL"},
      {"phase_lock_enable", false},
      {"phase_lock_offset", 0},
      {"signal_multiplier", 1},
      {"min_range_threshold_cm", static_cast<int>(std::lround(m.min_range_m * 100.0))},
  };
  j["calibration_status"] = {{"reflectivity", {{"valid", true}, {"timestamp", "2024-01-01T00:00:00"}}}};
  return j.dump(2);
}

}  // namespace rt::sim
