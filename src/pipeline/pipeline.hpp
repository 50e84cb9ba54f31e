// The daemon's pipeline: the only code that knows about threads.
//
//   ingest thread      FrameSource::next -> frame buffer
//        | ring A (SPSC, preallocated Frame buffers)
//   preprocess thread  Preprocessor::process -> base-frame points
//        | ring B (SPSC, preallocated TrackInput buffers)
//   tracking thread    Tracker::step -> Georeferencer::apply -> OutputSink
//                      -> TrafficMeasures::step -> OutputSink (traffic on)
//
// Each link is a pair of lock-free SPSC rings of buffer pointers: "full"
// (producer -> consumer) and "free" (consumer -> producer), so no buffer is
// allocated or copied per frame. Shedding (pipeline.shedding = freshest): a
// consumer always takes the newest queued frame and sheds the older ones; if
// waits for the next stage, it keeps draining its input the same way, so its
// producer always has a free buffer. (Only if a consumer is not scheduled for
// as long as the ring takes to fill does the producer shed the incoming
// frame.) Every shed frame is counted. With shedding =
// none the producer waits instead (offline replays lose no frame).
//
// Every frame carries its sensor time and arrival time; each stage stamps it.
// Latency per stage and end to end feed windows (last, mean, p99), and frames
// over the deadline are counted and logged, rate-limited.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "config/daemon_config.hpp"
#include "core/diagnostics.hpp"
#include "core/ingest_types.hpp"
#include "core/object_list.hpp"
#include "pipeline/spsc_ring.hpp"
#include "pipeline/wakeup.hpp"
#include "preprocess/preprocessor.hpp"
#include "track/tracker.hpp"
#include "traffic/traffic_measures.hpp"

namespace rt {

// CLOCK_REALTIME stamps of one frame's way through the pipeline [ns].
struct FrameTiming {
  std::int64_t sensor_stamp_ns = 0;  // the frame's own time (sensor or host clock)
  std::int64_t last_packet_ns = 0;   // arrival of the frame's last packet
  std::int64_t reference_ns = 0;     // what the deadline counts from (see deadline_reference)
  std::int64_t ready_ns = 0;         // the ingest stage queued the assembled frame
  std::int64_t popped_ns = 0;        // the preprocess stage took it from the queue
  std::int64_t preprocess_start_ns = 0;
  std::int64_t preprocess_end_ns = 0;
  std::int64_t track_start_ns = 0;
  std::int64_t track_end_ns = 0;
  std::int64_t publish_end_ns = 0;  // the sink (DDS write) returned
};

// Where the output goes: DDS and the recording in the daemon, a recorder in tests.
// Called on the tracking thread only.
class OutputSink {
 public:
  virtual ~OutputSink() = default;
  virtual void publish_objects(const ObjectList& list, const PointCloud& base_points, const FrameTiming& timing) noexcept = 0;
  virtual void publish_diagnostics(const DiagnosticsSnapshot& diagnostics) noexcept = 0;
  // The traffic stage's output of a frame (traffic.stats() closed intervals,
  // traffic.events() new events); called only when there is some.
  virtual void publish_traffic(const TrafficMeasures& /*traffic*/) noexcept {}
  // Non-empty once the JSON-lines recording has failed.
  virtual std::string recording_error() const { return {}; }
};

enum class Thread : std::uint8_t { kIngest = 0, kPreprocess, kTrack, kCount };
inline constexpr std::size_t kNumThreads = static_cast<std::size_t>(Thread::kCount);

// CLOCK_REALTIME now [ns since epoch].
std::int64_t realtime_ns() noexcept;

class Pipeline {
 public:
  // config_hash: shown in the diagnostics (config_hash() of the config room).
  Pipeline(const DaemonConfig& config, std::unique_ptr<FrameSource> source, OutputSink& sink, std::string version,
           std::string config_hash);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  void start();
  // Stops reading the source; frames in flight are finished and published.
  void request_stop() noexcept;
  // True once every thread has ended (stop requested, or a finite source ended).
  bool finished() const noexcept { return finished_threads_.load(std::memory_order_acquire) == kNumThreads; }
  void join();

  // Counters that advance while each thread's loop runs (idle waits included).
  std::array<std::uint64_t, kNumThreads> heartbeats() const noexcept;

  // Applies the live parts of a new configuration (SIGHUP); tracks are kept.
  void apply_config(const DaemonConfig& config, const std::string& config_hash);

  // Test-only fault switch: a stalled thread stops beating its heartbeat.
  void set_stalled(Thread t, bool stalled) noexcept;

  struct Status {
    double fps = 0.0;
    double latency_ms = 0.0;  // end-to-end, last frame
    std::uint32_t tracks = 0;
    std::uint64_t frames_processed = 0;
    std::uint64_t deadline_misses = 0;
    SensorState sensor_state = SensorState::kNoData;
    // Mounting drift (mounting.drift_check_s): checks that found it drifted,
    // and the last check's ground against the mounting in use.
    std::uint64_t mounting_drift_events = 0;
    double mounting_tilt_deg = 0.0;
    double mounting_height_offset_m = 0.0;
  };
  Status status() const noexcept;

  const std::string& source_description() const noexcept { return source_description_; }
  // Frames assembled by the source so far.
  std::uint64_t frames_assembled() const noexcept;
  // Why no frame was assembled: the packets received, the refusals by reason,
  // and a guess from the refused packets' size.
  std::string no_frame_reason() const;
  // Where and why the source's data is damaged (FrameSource::damage); empty = not.
  std::string source_damage() const { return source_->damage(); }

 private:
  struct TrackInput;

  void ingest_loop();
  void preprocess_loop();
  // The background model's file in preprocess.background.state_dir (preprocess thread).
  void load_background(BackgroundModel& model) const;
  void save_background(const BackgroundModel& model, bool& failed_before) const;
  void load_learned_lanes(LearnedLanes& lanes) const;
  void save_learned_lanes(const LearnedLanes& lanes, bool& failed_before) const;
  // The tracks held by the background, saved next to the model and restored at start.
  void load_held_tracks_into(Tracker& tracker) const;
  void save_held(const Tracker& tracker) const;
  void track_loop();
  void beat(Thread t) noexcept { heartbeats_[static_cast<std::size_t>(t)].fetch_add(1, std::memory_order_relaxed); }
  bool stalled(Thread t) noexcept;
  void publish_diagnostics(std::int64_t now_ns, SensorState state, const std::string& detail);
  SensorState evaluate_sensor_state(std::int64_t now_ns, std::string& detail) noexcept;
  struct LiveConfig {
    DaemonConfig config;
    std::string hash;
  };
  std::shared_ptr<const LiveConfig> pending_config(std::uint64_t& seen_generation);

  DaemonConfig config_;  // as at start; stages keep their own live copies
  std::unique_ptr<FrameSource> source_;
  std::string source_description_;
  OutputSink& sink_;
  std::string version_;
  Shedding shedding_;

  std::vector<std::unique_ptr<Frame>> frames_;
  std::vector<std::unique_ptr<TrackInput>> inputs_;
  SpscRing<Frame*> a_full_, a_free_;
  SpscRing<TrackInput*> b_full_, b_free_;
  Wakeup a_wakeup_;       // preprocess: new input, or a tracking buffer returned
  Wakeup a_free_wakeup_;  // ingest (shedding none): a buffer returned
  Wakeup b_wakeup_;       // tracking: new input

  std::atomic<bool> stop_{false};
  std::atomic<bool> ingest_done_{false};
  std::atomic<bool> preprocess_done_{false};
  std::atomic<std::size_t> finished_threads_{0};
  std::array<std::atomic<std::uint64_t>, kNumThreads> heartbeats_{};
  std::array<std::atomic<bool>, kNumThreads> stall_{};
  std::array<std::thread, kNumThreads> threads_;

  // Counters shared across threads.
  std::atomic<std::uint64_t> frames_shed_{0};
  std::atomic<std::uint64_t> frames_processed_{0};
  std::atomic<std::uint64_t> frames_too_large_{0};
  std::atomic<std::uint64_t> deadline_misses_{0};
  std::atomic<std::uint64_t> mounting_drift_events_{0};
  std::atomic<double> mounting_tilt_deg_{0.0};
  std::atomic<double> mounting_height_offset_m_{0.0};

  // Live configuration hand-over (SIGHUP): rare, so a mutex; the per-frame
  // path reads only the generation counter.
  std::mutex config_mutex_;
  std::shared_ptr<const LiveConfig> live_config_;
  std::atomic<std::uint64_t> config_generation_{0};

  // Status for the main thread (STATUS=), written by the tracking thread.
  std::atomic<double> status_fps_{0.0};
  std::atomic<double> status_latency_ms_{0.0};
  std::atomic<std::uint32_t> status_tracks_{0};
  std::atomic<SensorState> status_state_{SensorState::kNoData};

  // Owned by the tracking thread.
  struct TrackState;
  std::unique_ptr<TrackState> track_;
  std::size_t max_points_ = 0;  // per frame, for the stages' scratch buffers
  std::int64_t start_ns_ = 0;
};

}  // namespace rt
