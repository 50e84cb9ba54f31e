// Builds Ouster lidar packets by the firmware manual's layout, for tests of
// frame assembly under loss, duplication, reordering and restarts.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace rt::test {

// Nested (fw 2.4+/3.x) metadata for a small RNG19_RFL8_SIG16_NIR16 sensor.
inline std::string small_ouster_metadata(int beams = 4, int columns = 512, int cpp = 16) {
  std::string alt, azi;
  for (int i = 0; i < beams; ++i) {
    alt += (i ? "," : "") + std::to_string(10.0 - 20.0 * i / (beams - 1));
    azi += (i ? "," : "") + std::to_string(i % 2 ? 1.5 : -1.5);
  }
  return R"({"sensor_info": {"prod_line": "OS-TEST", "prod_sn": "1234", "initialization_id": 77},
    "beam_intrinsics": {"beam_altitude_angles": [)" +
         alt + R"(], "beam_azimuth_angles": [)" + azi + R"(],
      "lidar_origin_to_beam_origin_mm": 15.806,
      "beam_to_lidar_transform": [1,0,0,15.806, 0,1,0,0, 0,0,1,0, 0,0,0,1]},
    "lidar_intrinsics": {"lidar_to_sensor_transform": [-1,0,0,0, 0,-1,0,0, 0,0,1,38.195, 0,0,0,1]},
    "config_params": {"lidar_mode": ")" +
         std::to_string(columns) + R"(x10", "udp_port_lidar": 7502,
      "udp_profile_lidar": "RNG19_RFL8_SIG16_NIR16"},
    "lidar_data_format": {"columns_per_frame": )" +
         std::to_string(columns) + R"(, "columns_per_packet": )" + std::to_string(cpp) + R"(, "pixels_per_column": )" +
         std::to_string(beams) + R"(,
      "column_window": [0, )" +
         std::to_string(columns - 1) + R"(], "udp_profile_lidar": "RNG19_RFL8_SIG16_NIR16"}})";
}

// One RNG19 packet: frame `fid`, columns [first, first+cpp), every pixel at `range_mm`.
inline std::vector<std::uint8_t> rng19_packet(int beams, int cpp, std::uint16_t fid, int first, std::uint32_t range_mm,
                                              std::uint64_t t0_ns = 1700000000000000000ULL) {
  const std::size_t col = 12 + static_cast<std::size_t>(beams) * 12;
  std::vector<std::uint8_t> p(32 + static_cast<std::size_t>(cpp) * col + 32, 0);
  auto put16 = [&](std::size_t o, std::uint16_t v) { std::memcpy(&p[o], &v, 2); };
  auto put32 = [&](std::size_t o, std::uint32_t v) { std::memcpy(&p[o], &v, 4); };
  auto put64 = [&](std::size_t o, std::uint64_t v) { std::memcpy(&p[o], &v, 8); };
  put16(0, 1);
  put16(2, fid);
  for (int c = 0; c < cpp; ++c) {
    const std::size_t o = 32 + static_cast<std::size_t>(c) * col;
    const int mid = first + c;
    put64(o, t0_ns + static_cast<std::uint64_t>(mid) * 195312ULL);
    put16(o + 8, static_cast<std::uint16_t>(mid));
    put16(o + 10, 1);  // valid
    for (int i = 0; i < beams; ++i) {
      const std::size_t px = o + 12 + static_cast<std::size_t>(i) * 12;
      put32(px, range_mm);
      p[px + 4] = 50;
    }
  }
  return p;
}

}  // namespace rt::test
