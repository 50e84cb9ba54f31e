// The decoder for a configured sensor family, built from its metadata or
// calibration file. Throws std::runtime_error naming the file and the problem.
#pragma once

#include <memory>

#include "ingest/ouster_decoder.hpp"
#include "ingest/scan_decoder.hpp"
#include "ingest/source_config.hpp"

namespace rt {

struct SpinOptions;
SpinOptions spin_options(const SourceConfig& config);
std::unique_ptr<ScanDecoder> make_decoder(const SourceConfig& config);

// Which sensor sends UDP data packets of this size ("a Velodyne (VLP-16,
// VLP-32C, HDL-32E)"), or "" when none of the supported families does.
std::string sensor_of_packet_size(std::size_t bytes);

}  // namespace rt
