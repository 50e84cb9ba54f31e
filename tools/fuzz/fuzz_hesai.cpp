// Hesai decoder, every model: the first byte picks the model, the cut azimuth
// and the 40P's packet size; the rest is a stream of packets of that size.
//
// Kept across inputs: one decoder per model (7), restarted before each input
// with the input's cut azimuth, so memory is bounded by the models, not by the
// inputs. A decoder holds at most two frame buffers of its bound, lasers x
// 3600 x 2 points of 22 B: 376 lasers in all x 7200 x 22 B x 2 = 119 MB, plus
// the harness's popped frame (at most 20 MB, the QT128's) and the tables
// (< 1 MB). Under 150 MB, well under half of the smoke's 1 GB RSS limit.
#include <array>
#include <memory>

#include "fuzz_common.hpp"
#include "ingest/hesai_decoder.hpp"

namespace {
constexpr int kModels = 7;
constexpr int kLasers[kModels] = {40, 64, 64, 128, 16, 32, 32};
constexpr std::size_t kSizes[kModels] = {1262, 1198, 1072, 1127, 568, 1080, 820};

rt::HesaiDecoder& decoder(int m) {
  static std::array<std::unique_ptr<rt::HesaiDecoder>, kModels> decoders;
  auto& d = decoders[static_cast<std::size_t>(m)];
  if (!d) {
    rt::HesaiCalibration cal;
    cal.origin = "fuzz";
    for (int i = 0; i < kLasers[m]; ++i) {
      cal.elevation_deg.push_back(15.0 - 0.5 * i);
      cal.azimuth_deg.push_back(i % 3 - 1.0);
    }
    d = std::make_unique<rt::HesaiDecoder>(static_cast<rt::HesaiModel>(m), cal);
  }
  return *d;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // The first byte: bits 0-2 the model, 3-4 the cut azimuth, 7 the 40P's 1266 B variant.
  const int m = (data[0] & 7) % kModels;
  rt::SpinOptions o;
  o.cut_azimuth_deg = ((data[0] >> 3) & 3) * 90.0 + 11.0;
  auto& d = decoder(m);
  d.restart(o);
  const std::size_t packet = (m == 0 && (data[0] & 0x80)) ? 1266 : kSizes[m];
  rt::fuzz::feed_split(d, data + 1, size - 1, packet);
  return 0;
}
