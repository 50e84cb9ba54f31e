// Hesai decoder, every model: the first byte picks the model; the rest is a
// stream of packets of that model's size.
#include <memory>

#include "fuzz_common.hpp"
#include "ingest/hesai_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const int lasers[7] = {40, 64, 64, 128, 16, 32, 32};
  static const std::size_t sizes[7] = {1262, 1198, 1072, 1127, 568, 1080, 820};
  // The first byte: bits 0-2 the model, 3-4 the cut azimuth, 7 the 40P's
  // packet size. At most 64 configurations: each decoder holds two frame
  // buffers of its sensor's size, so one per byte value would exhaust memory.
  const std::uint8_t key = data[0] & 0x9F;
  const int m = (key & 7) % 7;
  rt::HesaiCalibration cal;
  cal.origin = "fuzz";
  for (int i = 0; i < lasers[m]; ++i) {
    cal.elevation_deg.push_back(15.0 - 0.5 * i);
    cal.azimuth_deg.push_back(i % 3 - 1.0);
  }
  rt::SpinOptions o;
  o.cut_azimuth_deg = ((key >> 3) & 3) * 90.0 + 11.0;
  // Built once per configuration (large tables); each input ends with a flush.
  static std::unique_ptr<rt::HesaiDecoder> cache[256];
  auto& d = cache[key];
  if (!d) d = std::make_unique<rt::HesaiDecoder>(static_cast<rt::HesaiModel>(m), cal, o);
  // The 40P also accepts its 1266 B variant: odd inputs use that size.
  const std::size_t packet = (m == 0 && (key & 0x80)) ? 1266 : sizes[m];
  rt::fuzz::feed_split(*d, data + 1, size - 1, packet);
  return 0;
}
