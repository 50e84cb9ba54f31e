#include "ingest/ouster_metadata.hpp"

#include <cmath>
#include <limits>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace rt {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw std::runtime_error("Ouster metadata " + origin + ": " + what);
}

// The first of `keys` present in `obj`, searching the nested sections too.
const json* find(const json& root, std::initializer_list<const char*> sections, const char* key) {
  for (const char* s : sections) {
    if (s[0] == '\0') {
      if (root.contains(key)) return &root.at(key);
    } else if (root.contains(s) && root.at(s).is_object() && root.at(s).contains(key)) {
      return &root.at(s).at(key);
    }
  }
  return nullptr;
}

std::vector<double> number_list(const json& v, const std::string& origin, const char* key) {
  if (!v.is_array()) fail(origin, std::string(key) + " is not a list");
  std::vector<double> out;
  out.reserve(v.size());
  for (const auto& e : v) {
    if (!e.is_number()) fail(origin, std::string(key) + " holds a non-number");
    out.push_back(e.get<double>());
  }
  return out;
}

std::array<double, 16> matrix16(const json& v, const std::string& origin, const char* key) {
  const auto l = number_list(v, origin, key);
  if (l.size() != 16) fail(origin, std::string(key) + " must hold 16 numbers (4x4 row-major), has " + std::to_string(l.size()));
  std::array<double, 16> m{};
  for (std::size_t i = 0; i < 16; ++i) m[i] = l[i];
  return m;
}

OusterProfile profile_from(const std::string& s, const std::string& origin) {
  if (s == "LEGACY") return OusterProfile::kLegacy;
  if (s == "RNG19_RFL8_SIG16_NIR16") return OusterProfile::kRng19Rfl8Sig16Nir16;
  if (s == "RNG19_RFL8_SIG16_NIR16_DUAL") return OusterProfile::kRng19Rfl8Sig16Nir16Dual;
  if (s == "RNG15_RFL8_NIR8") return OusterProfile::kRng15Rfl8Nir8;
  fail(origin, "unsupported udp_profile_lidar '" + s +
                   "' (supported: LEGACY, RNG19_RFL8_SIG16_NIR16, RNG19_RFL8_SIG16_NIR16_DUAL, RNG15_RFL8_NIR8)");
}

int int_of(const json& v, const std::string& origin, const char* key) {
  if (!v.is_number_integer()) fail(origin, std::string(key) + " is not an integer");
  return v.get<int>();
}

// An element of a number list that must be an integer in int's range.
int int_element(double d, const std::string& origin, const char* key) {
  if (!(d >= static_cast<double>(std::numeric_limits<int>::min()) && d <= static_cast<double>(std::numeric_limits<int>::max())) ||
      d != std::floor(d)) {
    fail(origin, std::string(key) + " holds " + std::to_string(d) + ", not an integer");
  }
  return static_cast<int>(d);
}

}  // namespace

const char* ouster_profile_name(OusterProfile p) noexcept {
  switch (p) {
    case OusterProfile::kLegacy: return "LEGACY";
    case OusterProfile::kRng19Rfl8Sig16Nir16: return "RNG19_RFL8_SIG16_NIR16";
    case OusterProfile::kRng19Rfl8Sig16Nir16Dual: return "RNG19_RFL8_SIG16_NIR16_DUAL";
    case OusterProfile::kRng15Rfl8Nir8: return "RNG15_RFL8_NIR8";
  }
  return "?";
}

std::size_t OusterMetadata::packet_size() const noexcept {
  const auto h = static_cast<std::size_t>(pixels_per_column);
  const auto c = static_cast<std::size_t>(columns_per_packet);
  switch (profile) {
    case OusterProfile::kLegacy: return c * (16 + h * 12 + 4);
    case OusterProfile::kRng19Rfl8Sig16Nir16: return 32 + c * (12 + h * 12) + 32;
    case OusterProfile::kRng19Rfl8Sig16Nir16Dual: return 32 + c * (12 + h * 16) + 32;
    case OusterProfile::kRng15Rfl8Nir8: return 32 + c * (12 + h * 4) + 32;
  }
  return 0;
}

OusterMetadata parse_ouster_metadata(const std::string& json_text, const std::string& origin) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const std::exception& e) {
    fail(origin, std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) fail(origin, "the top level is not a JSON object");

  OusterMetadata m;
  m.origin = origin;
  try {
    // Sections: "" = flat layout (fw <= 2.3); the others = nested layout (fw 2.4+ / 3.x).
    const auto info = {"", "sensor_info"};
    if (const json* v = find(root, info, "prod_line"); v && v->is_string()) m.prod_line = v->get<std::string>();
    if (const json* v = find(root, info, "prod_sn"); v) m.serial = v->is_string() ? v->get<std::string>() : v->dump();
    if (const json* v = find(root, info, "initialization_id"); v && v->is_number_unsigned()) m.init_id = v->get<std::uint64_t>();

    const json* alt = find(root, {"", "beam_intrinsics"}, "beam_altitude_angles");
    const json* azi = find(root, {"", "beam_intrinsics"}, "beam_azimuth_angles");
    if (!alt || !azi) fail(origin, "beam_altitude_angles / beam_azimuth_angles missing (is this an Ouster metadata file?)");
    m.beam_altitude_deg = number_list(*alt, origin, "beam_altitude_angles");
    m.beam_azimuth_deg = number_list(*azi, origin, "beam_azimuth_angles");

    // lidar_mode "WxF": columns per frame and frame rate. Firmware 3.x keeps it under config_params.
    const json* mode = find(root, {"", "config_params"}, "lidar_mode");
    if (mode) {
      if (!mode->is_string()) fail(origin, "lidar_mode is not a string");
      const std::string s = mode->get<std::string>();
      const auto xpos = s.find('x');
      int w = 0, f = 0;
      try {
        if (xpos == std::string::npos) throw std::invalid_argument("no x");
        w = std::stoi(s.substr(0, xpos));
        f = std::stoi(s.substr(xpos + 1));
      } catch (const std::exception&) {
        fail(origin, "lidar_mode '" + s + "' is not of the form <columns>x<rate>");
      }
      m.columns_per_frame = w;
      m.frame_rate_hz = f;
    }

    const auto fmt = {"data_format", "lidar_data_format"};
    if (const json* v = find(root, fmt, "columns_per_frame")) m.columns_per_frame = int_of(*v, origin, "columns_per_frame");
    if (const json* v = find(root, fmt, "columns_per_packet")) m.columns_per_packet = int_of(*v, origin, "columns_per_packet");
    m.pixels_per_column = static_cast<int>(m.beam_altitude_deg.size());
    if (const json* v = find(root, fmt, "pixels_per_column")) m.pixels_per_column = int_of(*v, origin, "pixels_per_column");
    if (const json* v = find(root, fmt, "fps"); v && v->is_number()) m.frame_rate_hz = v->get<double>();
    m.column_window = {0, m.columns_per_frame - 1};
    if (const json* v = find(root, fmt, "column_window")) {
      const auto l = number_list(*v, origin, "column_window");
      if (l.size() != 2) fail(origin, "column_window must hold two column indices");
      m.column_window = {int_element(l[0], origin, "column_window"), int_element(l[1], origin, "column_window")};
    }
    if (const json* v = find(root, fmt, "pixel_shift_by_row")) {
      for (double d : number_list(*v, origin, "pixel_shift_by_row"))
        m.pixel_shift_by_row.push_back(int_element(d, origin, "pixel_shift_by_row"));
    }
    // Absent profile = LEGACY (firmware before 2.2 has no udp_profile_lidar).
    if (const json* v = find(root, {"data_format", "lidar_data_format", "config_params"}, "udp_profile_lidar")) {
      if (!v->is_string()) fail(origin, "udp_profile_lidar is not a string");
      m.profile = profile_from(v->get<std::string>(), origin);
    }
    if (const json* v = find(root, {"", "config_params"}, "udp_port_lidar"); v && v->is_number_integer()) {
      m.udp_port_lidar = v->get<int>();
    }

    // Beam origin: firmware 2.4+ gives beam_to_lidar_transform; older files the
    // scalar lidar_origin_to_beam_origin_mm. Without either (the reduced OS-1
    // gen-1 files) the firmware manual's OS-1 value 12.163 mm applies.
    m.beam_to_lidar[3] = 12.163;
    if (const json* v = find(root, {"", "beam_intrinsics"}, "lidar_origin_to_beam_origin_mm")) {
      if (!v->is_number()) fail(origin, "lidar_origin_to_beam_origin_mm is not a number");
      m.beam_to_lidar[3] = v->get<double>();
    }
    if (const json* v = find(root, {"", "beam_intrinsics"}, "beam_to_lidar_transform")) {
      m.beam_to_lidar = matrix16(*v, origin, "beam_to_lidar_transform");
    }
    // Lidar -> sensor frame: the sensor frame's x axis points at the connector's
    // opposite side, hence the default 180 deg yaw; 36.18 mm is the OS-1 gen-1 lidar height.
    m.lidar_to_sensor = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1};
    if (const json* v = find(root, {"", "lidar_intrinsics"}, "lidar_to_sensor_transform")) {
      m.lidar_to_sensor = matrix16(*v, origin, "lidar_to_sensor_transform");
    }
  } catch (const nlohmann::json::exception& e) {
    fail(origin, std::string("unexpected field type: ") + e.what());
  }

  // Validation: a wrong file must stop the start, not produce garbage points.
  const int w = m.columns_per_frame;
  // Real sensors use 512, 1024, 2048 or 4096; the format itself works with any
  // count, and Ouster-format emulations of other lidars (the simulator's
  // E1R-class preset) use their own.
  if (w < 16 || w > 8192) {
    fail(origin, "columns_per_frame " + std::to_string(w) + " out of range 16..8192");
  }
  if (m.columns_per_packet < 1 || m.columns_per_packet > 64) {
    fail(origin, "columns_per_packet " + std::to_string(m.columns_per_packet) + " out of range 1..64");
  }
  if (m.pixels_per_column < 1 || m.pixels_per_column > 256) {
    fail(origin, "pixels_per_column " + std::to_string(m.pixels_per_column) + " out of range 1..256");
  }
  const auto h = static_cast<std::size_t>(m.pixels_per_column);
  if (m.beam_altitude_deg.size() != h || m.beam_azimuth_deg.size() != h) {
    fail(origin, "beam_altitude_angles has " + std::to_string(m.beam_altitude_deg.size()) + " and beam_azimuth_angles " +
                     std::to_string(m.beam_azimuth_deg.size()) + " entries, expected pixels_per_column = " + std::to_string(h));
  }
  for (std::size_t i = 0; i < h; ++i) {
    if (!(std::abs(m.beam_altitude_deg[i]) <= 90.0) || !(std::abs(m.beam_azimuth_deg[i]) <= 180.0)) {
      fail(origin, "beam angle of beam " + std::to_string(i) + " out of range");
    }
  }
  if (m.column_window[0] < 0 || m.column_window[0] >= w || m.column_window[1] < 0 || m.column_window[1] >= w) {
    fail(origin, "column_window [" + std::to_string(m.column_window[0]) + ", " + std::to_string(m.column_window[1]) +
                     "] outside 0.." + std::to_string(w - 1));
  }
  if (!(m.frame_rate_hz > 0.0 && m.frame_rate_hz <= 100.0)) fail(origin, "frame rate out of range");
  if (w % m.columns_per_packet != 0) fail(origin, "columns_per_frame is not a multiple of columns_per_packet");
  return m;
}

OusterMetadata load_ouster_metadata(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("Ouster metadata " + path + ": cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_ouster_metadata(ss.str(), path);
}

}  // namespace rt
