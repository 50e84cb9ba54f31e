// Ouster decoder, every profile: the first byte picks the profile, the rest
// is a stream of packets of that profile's size.
//
// Kept across inputs: four decoders (one per profile) whose metadata each
// input's decoder copies; each holds one frame of its window, 113 columns x
// 16 pixels x at most 2 returns (22 B a point: 80 kB). Each input builds and
// frees its own decoder, so under 1 MB is kept: far under half of the 1 GB
// limit.
#include <memory>

#include "fuzz_common.hpp"
#include "ingest/ouster_decoder.hpp"

namespace {
std::unique_ptr<rt::OusterDecoder> make(int profile) {
  rt::OusterMetadata m;
  m.columns_per_frame = 512;
  m.columns_per_packet = 16;
  m.pixels_per_column = 16;
  m.column_window = {500, 100};  // wraps: exercises the window arithmetic
  m.profile = static_cast<rt::OusterProfile>(profile);
  for (int i = 0; i < 16; ++i) {
    m.beam_altitude_deg.push_back(15.0 - 2.0 * i);
    m.beam_azimuth_deg.push_back(i % 2 ? 1.0 : -1.0);
  }
  m.beam_to_lidar[3] = 15.8;
  return std::make_unique<rt::OusterDecoder>(m);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::unique_ptr<rt::OusterDecoder> dec[4] = {make(0), make(1), make(2), make(3)};
  if (size < 1) return 0;
  const int p = data[0] % 4;
  // A fresh decoder per input keeps runs independent.
  rt::OusterDecoder d(dec[p]->metadata());
  rt::fuzz::feed_split(d, data + 1, size - 1, d.metadata().packet_size());
  return 0;
}
