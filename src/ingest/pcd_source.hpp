// A folder of PCD files played as frames (public roadside datasets ship
// decoded clouds, not packets), in file-name order, at a given rate or as fast
// as possible, optionally in a loop.
#pragma once

#include <string>
#include <vector>

#include "core/ingest_types.hpp"

namespace rt {

struct PcdFolderOptions {
  std::string folder;
  double rate_hz = 10.0;  // frames per second; 0 = as fast as possible
  bool loop = false;
};

class PcdFolderSource final : public FrameSource {
 public:
  // Throws std::runtime_error when the folder is missing or holds no .pcd file.
  explicit PcdFolderSource(PcdFolderOptions options);

  SourceStatus next(Frame& frame, std::chrono::milliseconds timeout) override;
  const IngestCounters& counters() const noexcept override { return counters_; }
  std::string describe() const override;
  std::size_t max_points_per_frame() const noexcept override { return max_points_; }

 private:
  PcdFolderOptions opt_;
  std::vector<std::string> files_;
  std::size_t index_ = 0;
  std::size_t max_points_ = 0;
  std::uint32_t frame_no_ = 0;
  std::int64_t next_due_ns_ = 0;  // steady clock [ns]
  std::int64_t stamp_base_ns_ = 0;
  IngestCounters counters_;
};

}  // namespace rt
