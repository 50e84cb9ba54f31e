// Builds the configured frame source. Throws std::runtime_error with a clear
// message when a file is missing or invalid (a start-up error).
#pragma once

#include <memory>

#include "core/ingest_types.hpp"
#include "ingest/source_config.hpp"

namespace rt {

std::unique_ptr<FrameSource> make_frame_source(const SourceConfig& config);

}  // namespace rt
