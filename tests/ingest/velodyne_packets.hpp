// A synthetic Velodyne packet for the ingest tests.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace rt::test {

// A VLP-16 single-return packet by the manual's layout: 12 blocks from azimuth
// `az0` in 0.4 deg steps, every channel at `raw` (2 mm units).
inline std::vector<std::uint8_t> vlp16_packet(int az0, std::uint32_t ts_us, std::uint16_t raw = 5000) {
  std::vector<std::uint8_t> p(1206, 0);
  for (int b = 0; b < 12; ++b) {
    std::uint8_t* blk = p.data() + b * 100;
    blk[0] = 0xFF;
    blk[1] = 0xEE;
    const auto az = static_cast<std::uint16_t>((az0 + b * 40) % 36000);
    std::memcpy(blk + 2, &az, 2);
    for (int j = 0; j < 32; ++j) {
      std::memcpy(blk + 4 + j * 3, &raw, 2);
      blk[4 + j * 3 + 2] = 9;
    }
  }
  std::memcpy(p.data() + 1200, &ts_us, 4);
  p[1204] = 0x37;
  p[1205] = 0x22;
  return p;
}

}  // namespace rt::test
