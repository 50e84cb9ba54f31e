#include "sim/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

// The spinning presets. Elevations (and Velodyne rot_correction / Hesai
// azimuth offsets) per packet channel, from the user manuals' tables as the
// factory calibration files give them.
constexpr std::array<double, 32> kVlp32cElevation{
    -25.0,  -1.0,  -1.667, -15.639, -11.31, 0.0,   -0.667, -8.843, -7.254, 0.333, -0.333, -6.148, -5.333, 1.333, 0.667,  -4.0,
    -4.667, 1.667, 1.0,    -3.667,  -3.333, 3.333, 2.333,  -2.667, -3.0,   7.0,   4.667,  -2.333, -2.0,   15.0,  10.333, -1.333};
constexpr std::array<double, 32> kVlp32cRot{-1.4, 4.2,  -1.4, 1.4,  -1.4, 1.4,  -4.2, 1.4,  -1.4, 4.2,  -1.4,
                                            1.4,  -4.2, 1.4,  -4.2, 1.4,  -1.4, 4.2,  -1.4, 4.2,  -4.2, 1.4,
                                            -1.4, 1.4,  -1.4, 1.4,  -1.4, 4.2,  -4.2, 1.4,  -1.4, 1.4};
constexpr std::array<double, 64> kPandar64Elevation{
    14.9,   11.05,  8.077,  5.075,  3.058,  2.046,   1.878,   1.706,   1.54,    1.369,   1.202,   1.031,  0.864,
    0.693,  0.526,  0.355,  0.187,  0.018,  -0.151,  -0.319,  -0.49,   -0.657,  -0.827,  -0.995,  -1.166, -1.333,
    -1.504, -1.67,  -1.842, -2.01,  -2.18,  -2.347,  -2.518,  -2.682,  -2.855,  -3.022,  -3.192,  -3.357, -3.53,
    -3.694, -3.866, -4.032, -4.203, -4.367, -4.54,   -4.702,  -4.874,  -5.039,  -5.211,  -5.373,  -5.547, -5.708,
    -5.88,  -6.043, -7.045, -8.041, -9.042, -10.027, -11.014, -11.988, -12.956, -13.912, -18.871, -24.879};
// Pandar64 channel azimuth offsets: 1-6 and 55-64 at -1.042 deg, 7-54 cycling through six offsets.
double pandar64_azimuth(int ch) noexcept {
  constexpr std::array<double, 6> kCycle{1.042, 3.125, 5.208, -5.208, -3.125, -1.042};
  if (ch < 6 || ch >= 54) return -1.042;
  return kCycle[static_cast<std::size_t>((ch - 6) % 6)];
}

constexpr std::array<const char*, 3> kSpinPresets{"vlp-16", "vlp-32c", "pandar64"};

// A Velodyne or Hesai: 1800 firing sequences a turn (0.2 deg), the full turn.
void make_spinning(const SensorSpec& spec, SensorModel& m) {
  if (spec.window_deg != 360.0)
    throw std::runtime_error("sensor preset " + spec.preset + ": a spinning sensor sending a full turn (window_deg 360 only)");
  if (spec.columns != 0) throw std::runtime_error("sensor preset " + spec.preset + ": its columns are fixed (no columns key)");
  if (spec.frame_rate_hz != 10.0) throw std::runtime_error("sensor preset " + spec.preset + ": simulated at 10 Hz only");
  if (spec.profile != UdpProfile::kRng19Rfl8Sig16Nir16)
    throw std::runtime_error("sensor preset " + spec.preset + ": profile is an Ouster key");
  m.columns_per_frame = 1800;
  m.origin_to_beam_mm = 0.0;
  // The rays are computed in the sensor frame (pixel_ray_sensor); the
  // simulator's culling frame turns it by 180 deg, as the Ouster's lidar
  // frame, so that measurement id 0 lies behind the sensor there too.
  m.lidar_to_sensor = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  m.udp_port_lidar = 2368;
  m.udp_port_imu = 0;
  if (spec.preset == "vlp-16") {
    // VLP-16 manual: laser n at -15 + n deg (n even) or n deg (n odd); a laser
    // every 2.304 us, a 16-laser firing sequence every 55.296 us, two a block.
    m.family = Family::kVelodyne;
    m.model = "VLP16";
    m.prod_line = "VLP-16";
    m.pixels_per_column = 16;
    for (int n = 0; n < 16; ++n) {
      m.altitude_deg.push_back(n % 2 == 0 ? -15.0 + n : static_cast<double>(n));
      m.azimuth_deg.push_back(0.0);
      m.fire_ns.push_back(n * 2304LL);
    }
    m.columns_per_block = 2;
    m.blocks_per_packet = 12;
    m.column_period_ns = 55296;
    m.distance_unit_mm = 2.0;
  } else if (spec.preset == "vlp-32c") {
    // VLP-32C manual: lasers fire in pairs (channels 2k, 2k+1) every 2.304 us, a
    // sequence of 32 every 55.296 us (with the recharge), one a block; 4 mm.
    m.family = Family::kVelodyne;
    m.model = "VLP32C";
    m.prod_line = "VLP-32C";
    m.pixels_per_column = 32;
    for (int n = 0; n < 32; ++n) {
      m.altitude_deg.push_back(kVlp32cElevation[static_cast<std::size_t>(n)]);
      m.azimuth_deg.push_back(kVlp32cRot[static_cast<std::size_t>(n)]);
      m.fire_ns.push_back((n / 2) * 2304LL);
    }
    m.columns_per_block = 1;
    m.blocks_per_packet = 12;
    m.column_period_ns = 55296;
    m.distance_unit_mm = 4.0;
  } else {
    // Pandar64 manual: 64 channels a block, 6 blocks a packet, 4 mm distance unit;
    // at 10 Hz a block every 0.2 deg.
    m.family = Family::kHesai;
    m.model = "Pandar64";
    m.prod_line = "Pandar64";
    m.pixels_per_column = 64;
    for (int n = 0; n < 64; ++n) {
      m.altitude_deg.push_back(kPandar64Elevation[static_cast<std::size_t>(n)]);
      m.azimuth_deg.push_back(pandar64_azimuth(n));
      m.fire_ns.push_back(0);
    }
    m.columns_per_block = 1;
    m.blocks_per_packet = 6;
    m.column_period_ns = 0;
    m.distance_unit_mm = 4.0;
  }
  m.columns_per_packet = m.columns_per_block * m.blocks_per_packet;
  m.pixel_shift_by_row.assign(static_cast<std::size_t>(m.pixels_per_column), 0);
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
  if (column_period_ns > 0) return column_period_ns * columns_per_frame;
  return static_cast<std::int64_t>(std::llround(1e9 / frame_rate_hz));
}

std::int64_t SensorModel::column_offset_ns(int measurement_id) const noexcept {
  if (column_period_ns > 0) return column_period_ns * measurement_id;
  return frame_period_ns() * measurement_id / columns_per_frame;
}

double SensorModel::encoder_angle(int measurement_id) const noexcept {
  return 2.0 * kPi * (1.0 - static_cast<double>(measurement_id) / columns_per_frame);
}

bool is_spinning_preset(const std::string& name) noexcept {
  return std::find(kSpinPresets.begin(), kSpinPresets.end(), name) != kSpinPresets.end();
}

bool is_sensor_preset(const std::string& name) noexcept {
  return name == "e1r" || find_ouster(name) != nullptr || is_spinning_preset(name);
}

std::string sensor_preset_names() {
  std::string names = "e1r";
  for (const auto& p : kOusterPresets) names += std::string(", ") + p.name;
  for (const char* p : kSpinPresets) names += std::string(", ") + p;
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
  } else if (is_spinning_preset(spec.preset)) {
    make_spinning(spec, m);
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
  m.frame_rate_hz =
      m.column_period_ns > 0 ? 1e9 / static_cast<double>(m.column_period_ns * m.columns_per_frame) : spec.frame_rate_hz;
  m.lidar_mode = std::to_string(m.columns_per_frame) + "x" + std::to_string(static_cast<int>(std::lround(spec.frame_rate_hz)));
  m.max_range_m = spec.max_range_m;
  m.min_range_m = spec.min_range_m;
  m.profile = spec.profile;
  m.serial = spec.serial & 0xFFFFFFFFFFULL;
  m.init_id = spec.init_id & 0xFFFFFFU;
  set_window(m, spec.window_deg);
  return m;
}

double spin_azimuth_deg(const SensorModel& m, int measurement_id, int beam) noexcept {
  const auto b = static_cast<std::size_t>(beam);
  const double n = m.columns_per_frame;
  if (m.family == Family::kHesai) return kTurnStartDeg + 360.0 * measurement_id / n + m.azimuth_deg[b];
  const double t = static_cast<double>(m.fire_ns[b]) / static_cast<double>(m.frame_period_ns());
  return kTurnStartDeg + 360.0 * (measurement_id / n + t) - m.azimuth_deg[b];
}

Ray pixel_ray_sensor(const SensorModel& m, int measurement_id, int beam) noexcept {
  if (m.spinning()) {
    const double a = spin_azimuth_deg(m, measurement_id, beam) * kPi / 180.0;
    const double w = m.altitude_deg[static_cast<std::size_t>(beam)] * kPi / 180.0;
    return Ray{{0.0, 0.0, 0.0}, {std::cos(w) * std::cos(a), -std::cos(w) * std::sin(a), std::sin(w)}};
  }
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

std::string sensor_file_name(const SensorModel& m) {
  switch (m.family) {
    case Family::kOuster: return "metadata.json";
    case Family::kVelodyne: return "calibration.yaml";
    case Family::kHesai: return "angle_correction.csv";
  }
  return "metadata.json";
}

std::string sensor_file_text(const SensorModel& m) {
  char buf[256];
  std::string out;
  if (m.family == Family::kVelodyne) {
    std::snprintf(buf, sizeof buf, "num_lasers: %d\ndistance_resolution: %.3f\nlasers:\n", m.pixels_per_column,
                  m.distance_unit_mm * 1e-3);
    out = buf;
    for (int n = 0; n < m.pixels_per_column; ++n) {
      const auto b = static_cast<std::size_t>(n);
      std::snprintf(buf, sizeof buf,
                    "- {laser_id: %d, rot_correction: %.17g, vert_correction: %.17g, dist_correction: 0.0, "
                    "vert_offset_correction: 0.0, horiz_offset_correction: 0.0}\n",
                    n, m.azimuth_deg[b] * kPi / 180.0, m.altitude_deg[b] * kPi / 180.0);
      out += buf;
    }
    return out;
  }
  if (m.family == Family::kHesai) {
    out = "Laser id,Elevation,Azimuth\n";
    for (int n = 0; n < m.pixels_per_column; ++n) {
      const auto b = static_cast<std::size_t>(n);
      std::snprintf(buf, sizeof buf, "%d,%.3f,%.3f\n", n + 1, m.altitude_deg[b], m.azimuth_deg[b]);
      out += buf;
    }
    return out;
  }
  return metadata_json(m);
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
