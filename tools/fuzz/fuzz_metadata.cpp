// Metadata and calibration parsers (start-up path): any text is parsed or
// refused with std::runtime_error, nothing else. The first byte picks the parser.
//
// Kept across inputs: nothing; every object is built and freed per input.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "core/point_cloud.hpp"
#include "ingest/hesai_decoder.hpp"
#include "ingest/ouster_decoder.hpp"
#include "ingest/pcd_io.hpp"
#include "ingest/velodyne_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (data[0] % 4) {
      case 0: {
        const auto m = rt::parse_ouster_metadata(text, "fuzz");
        rt::OusterDecoder d(m);  // a parsed file must give a working decoder
        (void)d;
        break;
      }
      case 1: (void)rt::parse_velodyne_calibration(text, "fuzz"); break;
      case 2: (void)rt::parse_hesai_calibration(text, "fuzz"); break;
      default: {
        rt::PointCloud c;
        rt::parse_pcd(text, "fuzz", c);
        break;
      }
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
