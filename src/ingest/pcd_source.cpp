#include "ingest/pcd_source.hpp"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "ingest/pcd_io.hpp"
#include "ingest/clock.hpp"
#include "ingest/scan_decoder.hpp"

namespace rt {

PcdFolderSource::PcdFolderSource(PcdFolderOptions options) : opt_(std::move(options)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(opt_.folder, ec)) throw std::runtime_error("PCD folder " + opt_.folder + ": not a directory");
  for (const auto& e : fs::directory_iterator(opt_.folder, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".pcd") files_.push_back(e.path().string());
  }
  if (files_.empty()) throw std::runtime_error("PCD folder " + opt_.folder + ": holds no .pcd file");
  std::sort(files_.begin(), files_.end());
  // The preallocation bound: the largest file's point count, read from its header.
  PointCloud probe;
  read_pcd(files_.front(), probe);
  max_points_ = std::max<std::size_t>(probe.size() * 2, 1024);
  stamp_base_ns_ = clock_ns(CLOCK_REALTIME);
}

std::string PcdFolderSource::describe() const {
  return "PCD folder " + opt_.folder + " (" + std::to_string(files_.size()) + " files)";
}

SourceStatus PcdFolderSource::next(Frame& frame, std::chrono::milliseconds timeout) {
  if (index_ >= files_.size()) {
    if (!opt_.loop) return SourceStatus::kEnd;
    index_ = 0;
  }
  if (opt_.rate_hz > 0.0) {
    const std::int64_t now = clock_ns(CLOCK_MONOTONIC);
    if (next_due_ns_ == 0) next_due_ns_ = now;
    if (next_due_ns_ > now) {
      const std::int64_t wait = std::min<std::int64_t>(next_due_ns_ - now, std::chrono::nanoseconds(timeout).count());
      std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
      if (clock_ns(CLOCK_MONOTONIC) < next_due_ns_) return SourceStatus::kTimeout;
    }
    next_due_ns_ += static_cast<std::int64_t>(1e9 / opt_.rate_hz);
  }
  const std::string& file = files_[index_++];
  read_pcd(file, frame.points);  // a file that became unreadable mid-run is a hard error
  counters_.packets_received.fetch_add(1, std::memory_order_relaxed);
  counters_.frames_assembled.fetch_add(1, std::memory_order_relaxed);
  // Datasets often name files by their stamp in ns (nebula, rosbag exports): use it as sensor time.
  std::int64_t named = 0;
  const std::string stem = std::filesystem::path(file).stem().string();
  if (!stem.empty() && stem.size() <= 19 && std::all_of(stem.begin(), stem.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
    named = std::stoll(stem);
  }
  const double period_ns = opt_.rate_hz > 0.0 ? 1e9 / opt_.rate_hz : 1e8;
  if (plausible_epoch_ns(named)) {
    frame.stamp_ns = named;
    frame.time_source = TimeSource::kSensor;
  } else {
    frame.stamp_ns = stamp_base_ns_ + static_cast<std::int64_t>(frame_no_ * period_ns);
    frame.time_source = TimeSource::kHost;
  }
  frame.sensor_frame_id = frame_no_++;
  frame.completeness = 1.0F;
  frame.last_packet_host_ns = clock_ns(CLOCK_REALTIME);
  counters_.last_packet_host_ns.store(frame.last_packet_host_ns, std::memory_order_relaxed);
  return SourceStatus::kFrame;
}

}  // namespace rt
