// The decoder for a configured sensor family, built from its metadata or
// calibration file. Throws std::runtime_error naming the file and the problem.
#pragma once

#include <memory>

#include "ingest/ouster_decoder.hpp"
#include "ingest/scan_decoder.hpp"
#include "ingest/source_config.hpp"

namespace rt {

std::unique_ptr<ScanDecoder> make_decoder(const SourceConfig& config);

}  // namespace rt
