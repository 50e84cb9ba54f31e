// Builds the configured frame source. Throws std::runtime_error with a clear
// message when a file is missing or invalid (a start-up error).
#pragma once

#include <memory>

#include "core/ingest_types.hpp"
#include "ingest/decoding_frame_source.hpp"
#include "ingest/source_config.hpp"
#include "ingest/udp_stream.hpp"

namespace rt {

std::unique_ptr<FrameSource> make_frame_source(const SourceConfig& config);

// A live UDP source over `stream`: its kernel drops counted with the
// decoder's losses, and with `hold` its waits held while the frame under
// assembly cannot be complete (UdpPacketStream::set_hold).
std::unique_ptr<DecodingFrameSource> make_udp_frame_source(std::unique_ptr<UdpPacketStream> stream,
                                                           std::unique_ptr<ScanDecoder> decoder, DecodingSourceOptions options,
                                                           bool hold);

}  // namespace rt
