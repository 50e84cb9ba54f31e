#include <catch2/catch.hpp>

#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "pipeline/pipeline.hpp"
#include "process.hpp"  // rt::test::eventually

namespace {

// A finite source of frames with scripted stamps, as fast as the pipeline takes them.
class ScriptedSource final : public rt::FrameSource {
 public:
  // period: pacing between frames (0 = as fast as the pipeline takes them).
  explicit ScriptedSource(std::vector<std::int64_t> stamps, std::chrono::microseconds period = {}, int points = 1000)
      : stamps_(std::move(stamps)), period_(period), points_(points) {}
  rt::SourceStatus next(rt::Frame& f, std::chrono::milliseconds) override {
    if (i_ >= stamps_.size()) return rt::SourceStatus::kEnd;
    if (period_.count() > 0) std::this_thread::sleep_for(period_);
    f.points.clear();
    for (int k = 0; k < points_; ++k) f.points.push_back(static_cast<float>(k % 50), 1.0F, -5.0F);
    f.stamp_ns = stamps_[i_++];
    f.last_packet_host_ns = rt::realtime_ns();
    counters_.frames_assembled.fetch_add(1);
    counters_.last_packet_host_ns.store(f.last_packet_host_ns);
    return rt::SourceStatus::kFrame;
  }
  const rt::IngestCounters& counters() const noexcept override { return counters_; }
  std::string describe() const override { return "scripted"; }
  std::size_t max_points_per_frame() const noexcept override { return static_cast<std::size_t>(points_); }

 private:
  std::vector<std::int64_t> stamps_;
  std::size_t i_ = 0;
  std::chrono::microseconds period_;
  int points_;
  rt::IngestCounters counters_;
};

// A source that never delivers a frame (a silent sensor).
class SilentSource final : public rt::FrameSource {
 public:
  rt::SourceStatus next(rt::Frame&, std::chrono::milliseconds timeout) override {
    std::this_thread::sleep_for(timeout);
    return rt::SourceStatus::kTimeout;
  }
  const rt::IngestCounters& counters() const noexcept override { return counters_; }
  std::string describe() const override { return "silent"; }
  std::size_t max_points_per_frame() const noexcept override { return 10; }

 private:
  rt::IngestCounters counters_;
};

class RecordingSink final : public rt::OutputSink {
 public:
  explicit RecordingSink(std::chrono::milliseconds delay = {}) : delay_(delay) {}
  void publish_objects(const rt::ObjectList& list, const rt::PointCloud&, const rt::FrameTiming& t) noexcept override {
    if (delay_.count() > 0) std::this_thread::sleep_for(delay_);
    std::lock_guard<std::mutex> lock(mu);
    seqs.push_back(list.frame_seq);
    stamps.push_back(list.sensor_stamp_ns);
    timings.push_back(t);
  }
  void publish_diagnostics(const rt::DiagnosticsSnapshot& d) noexcept override {
    std::lock_guard<std::mutex> lock(mu);
    diagnostics.push_back(d);
  }
  std::mutex mu;
  std::vector<std::uint64_t> seqs;
  std::vector<std::int64_t> stamps;
  std::vector<rt::FrameTiming> timings;
  std::vector<rt::DiagnosticsSnapshot> diagnostics;

 private:
  std::chrono::milliseconds delay_;
};

std::vector<std::int64_t> stamps_10hz(int n, std::int64_t start = 1'700'000'000'000'000'000LL) {
  std::vector<std::int64_t> s;
  for (int i = 0; i < n; ++i) s.push_back(start + i * 100'000'000LL);
  return s;
}

void run_to_end(rt::Pipeline& p) {
  p.start();
  for (int i = 0; i < 2000 && !p.finished(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(p.finished());
  p.join();
}

}  // namespace

TEST_CASE("without shedding every frame is processed once, in order, and the pipeline ends with the source", "[pipeline]") {
  rt::DaemonConfig cfg;
  cfg.pipeline.shedding = rt::Shedding::kNone;
  RecordingSink sink(std::chrono::milliseconds(1));
  rt::Pipeline p(cfg, std::make_unique<ScriptedSource>(stamps_10hz(60)), sink, "test", "hash");
  run_to_end(p);
  REQUIRE(sink.seqs.size() == 60);
  for (std::size_t i = 0; i < sink.seqs.size(); ++i) CHECK(sink.seqs[i] == i + 1);
  CHECK(p.status().frames_processed == 60);
  REQUIRE_FALSE(sink.diagnostics.empty());
  CHECK(sink.diagnostics.back().frames_processed == 60);
  CHECK(sink.diagnostics.back().frames_shed == 0);
  CHECK(sink.diagnostics.back().config_hash == "hash");
}

TEST_CASE("a slow stage sheds older frames, counts them, and the freshest frame wins", "[pipeline]") {
  rt::DaemonConfig cfg;
  cfg.pipeline.shedding = rt::Shedding::kFreshest;
  RecordingSink sink(std::chrono::milliseconds(20));  // the tracking stage falls far behind
  // A storm: frames at 500 Hz, 50 times the sensor's rate.
  rt::Pipeline p(cfg, std::make_unique<ScriptedSource>(stamps_10hz(300), std::chrono::microseconds(2000)), sink, "test", "hash");
  run_to_end(p);
  const auto& d = sink.diagnostics.back();
  CHECK(sink.seqs.size() < 300);
  CHECK(d.frames_processed + d.frames_shed == 300);
  REQUIRE_FALSE(sink.seqs.empty());
  CHECK(sink.seqs.back() == 300);  // the last frame is never the one shed
  for (std::size_t i = 1; i < sink.seqs.size(); ++i) CHECK(sink.seqs[i] > sink.seqs[i - 1]);
}

TEST_CASE("each stage stamps the frame, in order", "[pipeline]") {
  rt::DaemonConfig cfg;
  cfg.pipeline.shedding = rt::Shedding::kNone;
  RecordingSink sink;
  // Stamps from the host clock (a synchronised sensor): the deadline counts from them.
  const auto now = rt::realtime_ns();
  rt::Pipeline p(cfg, std::make_unique<ScriptedSource>(stamps_10hz(5, now - 600'000'000LL)), sink, "test", "hash");
  run_to_end(p);
  REQUIRE(sink.timings.size() == 5);
  for (const auto& t : sink.timings) {
    CHECK(t.reference_ns == t.sensor_stamp_ns);
    CHECK(t.preprocess_start_ns <= t.preprocess_end_ns);
    CHECK(t.preprocess_end_ns <= t.track_start_ns);
    CHECK(t.track_start_ns <= t.track_end_ns);
  }
  CHECK(sink.diagnostics.back().end_to_end.mean_ms > 0.0);
}

TEST_CASE("an unsynchronised sensor clock counts the deadline from the last packet", "[pipeline]") {
  rt::DaemonConfig cfg;
  cfg.pipeline.shedding = rt::Shedding::kNone;
  RecordingSink sink;
  rt::Pipeline p(cfg, std::make_unique<ScriptedSource>(stamps_10hz(3, 1'000'000'000LL)), sink, "test", "hash");
  run_to_end(p);
  REQUIRE(sink.timings.size() == 3);
  for (const auto& t : sink.timings) CHECK(t.reference_ns == t.last_packet_ns);
}

TEST_CASE("a repeated sensor stamp is skipped, a step back resets and goes on", "[pipeline]") {
  rt::DaemonConfig cfg;
  cfg.pipeline.shedding = rt::Shedding::kNone;
  RecordingSink sink;
  auto s = stamps_10hz(4);
  s.push_back(s.back());                   // the same frame again
  s.push_back(s.front() - 500'000'000LL);  // the sensor restarted: time went back
  s.push_back(s.back() + 100'000'000LL);
  rt::Pipeline p(cfg, std::make_unique<ScriptedSource>(s), sink, "test", "hash");
  run_to_end(p);
  REQUIRE(sink.stamps.size() == 6);
  CHECK(sink.stamps[4] == s[5]);
  CHECK(sink.diagnostics.back().frames_shed == 1);
}

TEST_CASE("heartbeats advance while idle, and stop while a stage is stalled", "[pipeline]") {
  rt::DaemonConfig cfg;
  RecordingSink sink;
  rt::Pipeline p(cfg, std::make_unique<SilentSource>(), sink, "test", "hash");
  p.start();
  // Every wait is a poll with a deadline: a loaded machine slows the beats,
  // it does not change which ones advance.
  const auto kTrack = static_cast<std::size_t>(rt::Thread::kTrack);
  const auto kIngest = static_cast<std::size_t>(rt::Thread::kIngest);
  const auto before = p.heartbeats();
  CHECK(rt::test::eventually([&] {
    const auto now = p.heartbeats();
    for (std::size_t i = 0; i < before.size(); ++i)
      if (now[i] <= before[i]) return false;
    return true;
  }));

  // Stalled: the track beat stands still while the ingest beat goes on. Read
  // until a window where ingest advanced 5 times and track not at all (the
  // beat in progress when the stall was set may still land first); a stall
  // that does not stop the track beat never gives one.
  p.set_stalled(rt::Thread::kTrack, true);
  auto stalled_a = p.heartbeats();
  auto stalled_b = stalled_a;
  const bool track_stood = rt::test::eventually([&] {
    stalled_b = p.heartbeats();
    if (stalled_b[kTrack] != stalled_a[kTrack]) {
      stalled_a = stalled_b;  // start the window again
      return false;
    }
    return stalled_b[kIngest] >= stalled_a[kIngest] + 5;
  });
  CHECK(track_stood);
  CHECK(stalled_b[kTrack] == stalled_a[kTrack]);
  CHECK(stalled_b[kIngest] > stalled_a[kIngest]);

  p.set_stalled(rt::Thread::kTrack, false);
  CHECK(rt::test::eventually([&] { return p.heartbeats()[kTrack] > stalled_b[kTrack]; }));
  p.request_stop();
  p.join();
  REQUIRE_FALSE(sink.diagnostics.empty());
  CHECK(sink.diagnostics.front().sensor_state == rt::SensorState::kNoData);
}
