// Velodyne decoder, every model: the first byte picks the model and the
// azimuth mode; the rest is a stream of 1206 B packets.
#include <memory>

#include "fuzz_common.hpp"
#include "ingest/velodyne_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // The first byte: bits 0-1 the model, 2-3 the cut azimuth, 7 the azimuth
  // mode. At most 32 configurations: each decoder holds two frame buffers of
  // its sensor's size, so one per byte value would exhaust memory.
  const std::uint8_t key = data[0] & 0x8F;
  const auto model = static_cast<rt::VelodyneModel>(key % 4);
  rt::VelodyneCalibration cal;
  cal.origin = "fuzz";
  for (int i = 0; i < rt::velodyne_lasers(model); ++i) {
    cal.lasers.push_back({.rot_correction = 0.01 * (i % 5), .vert_correction = 0.02 * (i % 17) - 0.15,
                          .dist_correction = 0.01, .vert_offset = 0.01, .horiz_offset = -0.02});
  }
  rt::SpinOptions o;
  o.cut_azimuth_deg = ((key >> 2) & 3) * 90.0 + 6.0;
  o.ros_compatible_azimuth = (key & 0x80) != 0;
  o.fov_min_deg = 300;
  o.fov_max_deg = 60;
  // Decoders are built once per configuration (their tables are large); each
  // input ends with a flush, so little state carries over.
  static std::unique_ptr<rt::VelodyneDecoder> cache[256];
  auto& d = cache[key];
  if (!d) d = std::make_unique<rt::VelodyneDecoder>(model, cal, o);
  rt::fuzz::feed_split(*d, data + 1, size - 1, 1206);
  return 0;
}
