// roadside-bench-backbone: the backbone's own costs, printed as figures.
//   1. the DDS write of a 100-object list (p50, p99), with a subscriber matched;
//   2. end-to-end latency of the empty pipeline (frame in -> DDS write returned);
//   3. RSS of the process with the pipeline idle.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <thread>
#include <vector>

#include "app/cli.hpp"
#include "config/config_loader.hpp"
#include "daemon/output_sink.hpp"
#include "dds/dds_publisher.hpp"
#include "dds/dds_subscriber.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/process_usage.hpp"

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k =
      static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), p / 100.0 * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Empty frames at a fixed rate, stamped with the host clock.
class EmptySource final : public rt::FrameSource {
 public:
  EmptySource(int frames, std::chrono::microseconds period) : left_(frames), period_(period) {}
  rt::SourceStatus next(rt::Frame& f, std::chrono::milliseconds) override {
    if (left_-- <= 0) return rt::SourceStatus::kEnd;
    std::this_thread::sleep_for(period_);
    f.points.clear();
    f.stamp_ns = rt::realtime_ns();
    f.last_packet_host_ns = f.stamp_ns;
    counters_.frames_assembled.fetch_add(1);
    counters_.last_packet_host_ns.store(f.stamp_ns);
    return rt::SourceStatus::kFrame;
  }
  const rt::IngestCounters& counters() const noexcept override { return counters_; }
  std::string describe() const override { return "empty frames"; }
  std::size_t max_points_per_frame() const noexcept override { return 16; }

 private:
  int left_;
  std::chrono::microseconds period_;
  rt::IngestCounters counters_;
};

// Wraps the daemon's sink and keeps each frame's latency.
class TimingSink final : public rt::OutputSink {
 public:
  explicit TimingSink(rt::OutputSink& inner) : inner_(inner) {}
  void publish_objects(const rt::ObjectList& l, const rt::PointCloud& p, const rt::FrameTiming& t) noexcept override {
    inner_.publish_objects(l, p, t);
    latencies_ms.push_back(static_cast<double>(rt::realtime_ns() - t.reference_ns) * 1e-6);
  }
  void publish_diagnostics(const rt::DiagnosticsSnapshot& d) noexcept override { inner_.publish_diagnostics(d); }
  std::vector<double> latencies_ms;

 private:
  rt::OutputSink& inner_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roadside-bench-backbone: publish cost, empty-pipeline latency and idle RSS"};
  int writes = 2000, frames = 500, domain = 77;
  app.add_option("--writes", writes, "DDS writes of the 100-object list");
  app.add_option("--frames", frames, "frames through the empty pipeline (100 Hz)");
  rt::app::add_domain_option(app, domain, "DDS domain id");
  CLI11_PARSE(app, argc, argv);

  rt::DaemonConfig config = rt::load_config("");
  config.dds.domain_id = domain;

  // 1. Publish cost with one subscriber matched.
  {
    rt::DdsPublisher pub(config.dds, "bench", 1024);
    rt::DdsSubscriber sub(config.dds);
    rt::ObjectList list;
    list.objects.resize(100);
    for (std::size_t i = 0; i < list.objects.size(); ++i) list.objects[i].id = static_cast<std::uint32_t>(i);
    for (int i = 0; i < 50 && sub.matched_object_writers() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::vector<double> us;
    std::thread drain([&] {
      for (int i = 0; i < writes / 10 + 50; ++i)
        sub.poll(
            std::chrono::milliseconds(5), [](const auto&) {}, [](const auto&) {});
    });
    for (int i = 0; i < writes; ++i) {
      list.frame_seq = static_cast<std::uint64_t>(i);
      const auto t0 = std::chrono::steady_clock::now();
      pub.publish_objects(list, rt::realtime_ns(), 1.0);
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      if (i % 10 == 0) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    drain.join();
    std::printf("publish 100-object list (dds_write, %d writes, 1 subscriber): p50 %.1f us, p99 %.1f us, max %.1f us\n", writes,
                percentile(us, 50), percentile(us, 99), *std::max_element(us.begin(), us.end()));
  }

  // 2. The empty pipeline, end to end, with the daemon's real DDS sink.
  {
    config.pipeline.shedding = rt::Shedding::kNone;
    rt::DaemonOutput output(config);
    TimingSink sink(output);
    rt::Pipeline p(config, std::make_unique<EmptySource>(frames, std::chrono::microseconds(10000)), sink, "bench", "bench");
    p.start();
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const auto idle = rt::read_process_usage();
    while (!p.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    p.join();
    const auto& l = sink.latencies_ms;
    std::printf("empty pipeline, frame in -> DDS write returned (%zu frames at 100 Hz): p50 %.3f ms, p99 %.3f ms, max %.3f ms\n",
                l.size(), percentile(l, 50), percentile(l, 99), l.empty() ? 0.0 : *std::max_element(l.begin(), l.end()));
    std::printf("RSS with the pipeline running idle (buffers reserved, untouched): %.1f MB\n",
                static_cast<double>(idle.rss_bytes) / 1e6);
  }
  return 0;
}
