// A small decoder written in the test from the Ouster manual (not the
// simulator's code): reads the metadata JSON and the packets, and turns ranges
// into base-frame points with the published xyz formula and the mounting.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/mounting.hpp"

namespace rt::test {

struct RefMeta {
  int cols = 0, cpp = 0, px = 0, win0 = 0, win1 = 0;
  bool legacy = false;
  std::vector<double> alt, az;
  double n = 0;
  std::array<double, 16> l2s{};
  int port = 0;
  std::string prod_sn;
  std::uint32_t init_id = 0;
};

inline RefMeta parse_meta(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  RefMeta m;
  const auto& f = j.at("lidar_data_format");
  m.cols = f.at("columns_per_frame");
  m.cpp = f.at("columns_per_packet");
  m.px = f.at("pixels_per_column");
  m.win0 = f.at("column_window")[0];
  m.win1 = f.at("column_window")[1];
  m.legacy = f.at("udp_profile_lidar") == "LEGACY";
  const auto& b = j.at("beam_intrinsics");
  m.alt = b.at("beam_altitude_angles").get<std::vector<double>>();
  m.az = b.at("beam_azimuth_angles").get<std::vector<double>>();
  m.n = b.at("lidar_origin_to_beam_origin_mm");
  const auto t = j.at("lidar_intrinsics").at("lidar_to_sensor_transform").get<std::vector<double>>();
  for (std::size_t i = 0; i < 16; ++i) m.l2s[i] = t.at(i);
  m.port = j.at("config_params").at("udp_port_lidar");
  m.prod_sn = j.at("sensor_info").at("prod_sn");
  m.init_id = j.at("sensor_info").at("initialization_id");
  return m;
}

inline std::uint64_t rd(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

struct RefPixel {
  int mid, beam;
  std::uint32_t range_mm;
  std::int64_t ts;
  std::array<double, 3> base;
};

struct RefPacketInfo {
  int packet_type = -1, frame_id = -1;
  std::uint32_t init_id = 0;
  std::uint64_t serial = 0;
  int valid_columns = 0;
};

// Decodes one packet; appends the returns (range != 0) of valid columns.
inline RefPacketInfo decode_packet(const RefMeta& m, const MountingConfig& mount, const std::uint8_t* p, std::size_t size,
                                   std::vector<RefPixel>& out) {
  constexpr double kPi = 3.14159265358979323846;
  RefPacketInfo info;
  const std::size_t col_size = m.legacy ? 16 + 12 * m.px + 4 : 12 + 12 * m.px;
  const std::size_t expect = m.legacy ? m.cpp * col_size : 32 + m.cpp * col_size + 32;
  if (size != expect) return info;
  const std::uint8_t* c = p;
  if (!m.legacy) {
    info.packet_type = static_cast<int>(rd(p, 2));
    info.frame_id = static_cast<int>(rd(p + 2, 2));
    info.init_id = static_cast<std::uint32_t>(rd(p + 4, 3));
    info.serial = rd(p + 7, 5);
    c += 32;
  }
  const auto tf = sensor_to_base(mount);
  for (int k = 0; k < m.cpp; ++k, c += col_size) {
    const auto ts = static_cast<std::int64_t>(rd(c, 8));
    const int mid = static_cast<int>(rd(c + 8, 2));
    bool valid;
    const std::uint8_t* px;
    if (m.legacy) {
      info.frame_id = static_cast<int>(rd(c + 10, 2));
      valid = rd(c + 16 + 12 * m.px, 4) == 0xFFFFFFFFULL;
      px = c + 16;
    } else {
      valid = (c[10] & 1U) != 0;
      px = c + 12;
    }
    if (!valid) continue;
    ++info.valid_columns;
    const double te = 2 * kPi * (1.0 - static_cast<double>(mid) / m.cols);
    for (int b = 0; b < m.px; ++b, px += 12) {
      const auto r = static_cast<std::uint32_t>(rd(px, 4) & (m.legacy ? 0xFFFFFU : 0x7FFFFU));
      if (r == 0) continue;
      const double ta = -2 * kPi * m.az[static_cast<std::size_t>(b)] / 360.0;
      const double phi = 2 * kPi * m.alt[static_cast<std::size_t>(b)] / 360.0;
      const double rr = r;
      const double x = (rr - m.n) * std::cos(te + ta) * std::cos(phi) + m.n * std::cos(te);
      const double y = (rr - m.n) * std::sin(te + ta) * std::cos(phi) + m.n * std::sin(te);
      const double z = (rr - m.n) * std::sin(phi);
      const auto& t = m.l2s;
      const double sx = (t[0] * x + t[1] * y + t[2] * z + t[3]) / 1000.0;
      const double sy = (t[4] * x + t[5] * y + t[6] * z + t[7]) / 1000.0;
      const double sz = (t[8] * x + t[9] * y + t[10] * z + t[11]) / 1000.0;
      out.push_back({mid, b, r, ts, tf.apply(sx, sy, sz)});
    }
  }
  return info;
}

}  // namespace rt::test
