// Velodyne decoder, every model: the first byte picks the model, the cut
// azimuth and the azimuth mode; the rest is a stream of 1206 B packets.
//
// Kept across inputs: one decoder per model (4), restarted before each input
// with the input's options, so memory is bounded by the models, not by the
// inputs. A decoder holds at most two frame buffers of its bound (VLP-16
// 140,800 points, VLP-32C and HDL-32E 281,600, VLS-128 535,040; 22 B each):
// 1.24 M points x 22 B x 2 = 55 MB, plus the harness's popped frame (12 MB)
// and the tables (< 1 MB). Under 70 MB, well under half of the 1 GB limit.
#include <array>
#include <memory>

#include "fuzz_common.hpp"
#include "ingest/velodyne_decoder.hpp"

namespace {
constexpr int kModels = 4;

rt::VelodyneDecoder& decoder(int m) {
  static std::array<std::unique_ptr<rt::VelodyneDecoder>, kModels> decoders;
  auto& d = decoders[static_cast<std::size_t>(m)];
  if (!d) {
    const auto model = static_cast<rt::VelodyneModel>(m);
    rt::VelodyneCalibration cal;
    cal.origin = "fuzz";
    for (int i = 0; i < rt::velodyne_lasers(model); ++i) {
      cal.lasers.push_back({.rot_correction = 0.01 * (i % 5),
                            .vert_correction = 0.02 * (i % 17) - 0.15,
                            .dist_correction = 0.01,
                            .vert_offset = 0.01,
                            .horiz_offset = -0.02});
    }
    d = std::make_unique<rt::VelodyneDecoder>(model, cal);
  }
  return *d;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // The first byte: bits 0-1 the model, 2-3 the cut azimuth, 7 the azimuth mode.
  rt::SpinOptions o;
  o.cut_azimuth_deg = ((data[0] >> 2) & 3) * 90.0 + 6.0;
  o.ros_compatible_azimuth = (data[0] & 0x80) != 0;
  o.fov_min_deg = 300;
  o.fov_max_deg = 60;
  auto& d = decoder(data[0] % kModels);
  d.restart(o);
  rt::fuzz::feed_split(d, data + 1, size - 1, 1206);
  return 0;
}
