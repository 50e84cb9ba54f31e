#include "ingest/frame_source_factory.hpp"

#include <cmath>
#include <ctime>
#include <stdexcept>
#include <thread>

namespace rt {
namespace {

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// PLACEHOLDER (skeleton): a synthetic 10 Hz frame of one box moving across a
// ground grid, in the sensor frame of an upright sensor. The simulator work
// replaces it with ray-cast Ouster packets through the real decoder.
class SyntheticSource final : public FrameSource {
 public:
  SourceStatus next(Frame& frame, std::chrono::milliseconds timeout) override {
    (void)timeout;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    frame.points.clear();
    const double t = static_cast<double>(n_) * 0.1;
    for (int i = 0; i < 100; ++i) {
      for (int j = 0; j < 100; ++j) {
        frame.points.push_back(static_cast<float>(i) * 0.3F, static_cast<float>(j) * 0.3F - 15.0F, -5.9F);
      }
    }
    const double bx = 5.0 + std::fmod(t * 2.0, 20.0);
    for (int i = 0; i < 20; ++i)
      for (int k = 0; k < 10; ++k)
        frame.points.push_back(static_cast<float>(bx + i * 0.2), 0.0F, static_cast<float>(-5.9 + 0.3 + k * 0.15));
    frame.stamp_ns = realtime_ns();
    frame.last_packet_host_ns = frame.stamp_ns;
    frame.sensor_frame_id = static_cast<std::uint32_t>(n_++);
    counters_.frames_assembled.fetch_add(1);
    counters_.packets_received.fetch_add(1);
    return SourceStatus::kFrame;
  }
  const IngestCounters& counters() const noexcept override { return counters_; }
  std::string describe() const override { return "synthetic placeholder"; }
  std::size_t max_points_per_frame() const noexcept override { return 20000; }

 private:
  IngestCounters counters_;
  std::uint64_t n_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> make_frame_source(const SourceConfig& config) {
  if (config.type == SourceType::kSimulated) return std::make_unique<SyntheticSource>();
  throw std::runtime_error("source type not implemented yet");
}

}  // namespace rt
