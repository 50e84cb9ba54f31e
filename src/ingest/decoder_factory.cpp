#include "ingest/decoder_factory.hpp"

#include <stdexcept>

namespace rt {

std::unique_ptr<ScanDecoder> make_decoder(const SourceConfig& c) {
  if (c.metadata.empty()) throw std::runtime_error("source: 'metadata' (the sensor's metadata / calibration file) is required");
  switch (c.family) {
    case SensorFamily::kOuster:
      return std::make_unique<OusterDecoder>(load_ouster_metadata(c.metadata),
                                             OusterDecodeOptions{.second_return = c.ouster_second_return});
    case SensorFamily::kVelodyne:
    case SensorFamily::kHesai:
      break;
  }
  throw std::runtime_error("source: this sensor family is not implemented yet");
}

}  // namespace rt
