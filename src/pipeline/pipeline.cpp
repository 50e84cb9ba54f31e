#include "pipeline/pipeline.hpp"

#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>

#include "calibrate/ground_fit.hpp"
#include "geo/georeferencer.hpp"
#include "ingest/decoder_factory.hpp"
#include "track/held_tracks.hpp"
#include "pipeline/latency_window.hpp"
#include "pipeline/process_usage.hpp"

namespace rt {

std::int64_t realtime_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

namespace {

constexpr auto kIdleWait = std::chrono::milliseconds(50);  // bounds heartbeat gaps while idle
constexpr double kNsPerMs = 1e6;

double ms_between(std::int64_t from_ns, std::int64_t to_ns) noexcept { return static_cast<double>(to_ns - from_ns) / kNsPerMs; }

// The deadline counts from the frame's sensor time when that clock agrees with
// the host's (PTP-synchronised sensor, or the simulator); otherwise (a replayed
// capture, an unsynchronised sensor) from the arrival of its last packet.
std::int64_t deadline_reference(const Frame& f) noexcept {
  constexpr std::int64_t kSync = 1000000000LL;  // 1 s
  const std::int64_t diff = f.last_packet_host_ns - f.stamp_ns;
  if (f.stamp_ns > 0 && diff >= -kSync && diff <= kSync) return f.stamp_ns;
  return f.last_packet_host_ns;
}

void name_thread(const char* name) noexcept { pthread_setname_np(pthread_self(), name); }

// SCHED_FIFO for the calling pipeline thread (PipelineConfig::realtime_priority).
void set_realtime(const char* name, int priority) noexcept {
  if (priority <= 0) return;
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (rc != 0) {
    spdlog::warn("{}: real-time priority {} refused ({}); running on the normal scheduler", name, priority, std::strerror(rc));
  } else {
    spdlog::info("{}: SCHED_FIFO priority {}", name, priority);
  }
}

}  // namespace

// A preprocessed frame, handed from the preprocess stage to the tracking stage.
struct Pipeline::TrackInput {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  float completeness = 1.0F;
  PointCloud points;             // base frame, object points
  PointCloud background_points;  // base frame, the background's returns above the ground (model on)
  PreprocessStats stats;
  BackgroundStatus background;
  FrameTiming timing;
};

// State that only the tracking thread touches.
struct Pipeline::TrackState {
  TrackState(const DaemonConfig& c, std::size_t max_points)
      : tracker(c.detection, c.tracking, max_points, view_limits(c)), georef(c.georef), traffic(c.traffic), config(c) {}
  Tracker tracker;
  Georeferencer georef;
  TrafficMeasures traffic;  // idle (no cost) without lines and zones
  DaemonConfig config;
  std::string config_hash;
  ObjectList list;
  std::array<LatencyWindow, kNumStages> stages;
  LatencyWindow end_to_end;
  PreprocessStats last_pre;
  BackgroundStatus last_background;
  std::int64_t last_background_ns = 0;  // host time of last_background
  TrackerStats last_track;
  std::array<std::uint64_t, kNumMeasurementCases> measurement_cases{};  // since start
  std::int64_t last_stamp_ns = 0;
  std::int64_t next_diag_ns = 0;
  std::int64_t last_deadline_log_ns = 0;
  std::uint64_t misses_since_log = 0;
  SensorState state = SensorState::kNoData;
  // Previous diagnostics sample, for rates and "degraded".
  std::int64_t prev_diag_ns = 0;
  double prev_cpu_s = 0.0;
  std::uint64_t prev_frames = 0;
  std::uint64_t prev_degraded_events = 0;
  std::int64_t last_degraded_ns = 0;  // when incomplete/refused/shed counts last grew
  std::uint64_t prev_frames_assembled = 0;
  std::int64_t last_frame_assembled_ns = 0;
};

Pipeline::Pipeline(const DaemonConfig& config, std::unique_ptr<FrameSource> source, OutputSink& sink, std::string version,
                   std::string config_hash)
    : config_(config),
      source_(std::move(source)),
      source_description_(source_->describe()),
      sink_(sink),
      version_(std::move(version)),
      shedding_(config.pipeline.shedding),
      a_full_(static_cast<std::size_t>(config.pipeline.ring_slots) + 2),
      a_free_(static_cast<std::size_t>(config.pipeline.ring_slots) + 2),
      b_full_(static_cast<std::size_t>(config.pipeline.ring_slots) + 2),
      b_free_(static_cast<std::size_t>(config.pipeline.ring_slots) + 2) {
  // ring_slots frames may queue per link, plus one held by each side.
  const std::size_t buffers = static_cast<std::size_t>(config.pipeline.ring_slots) + 2;
  // Sized once for the largest frame: the source's own maximum unless configured.
  const std::size_t max_points = config.pipeline.max_points > 0 ? static_cast<std::size_t>(config.pipeline.max_points)
                                                                : std::max<std::size_t>(source_->max_points_per_frame(), 1024);
  for (std::size_t i = 0; i < buffers; ++i) {
    frames_.push_back(std::make_unique<Frame>());
    frames_.back()->points.reserve(max_points);
    a_free_.push(frames_.back().get());
    inputs_.push_back(std::make_unique<TrackInput>());
    inputs_.back()->points.reserve(max_points);
    if (config.preprocess.background.enabled) inputs_.back()->background_points.reserve(max_points / 2);
    b_free_.push(inputs_.back().get());
  }
  max_points_ = max_points;
  track_ = std::make_unique<TrackState>(config, max_points);
  track_->config_hash = std::move(config_hash);
  // Before the first frame: learning (or loaded; the first frame says which).
  track_->last_background.state = config.preprocess.background.enabled ? BackgroundState::kLearning : BackgroundState::kOff;
  track_->list.objects.reserve(1024);
}

Pipeline::~Pipeline() {
  request_stop();
  join();
}

void Pipeline::start() {
  start_ns_ = realtime_ns();
  threads_[0] = std::thread([this] { ingest_loop(); });
  threads_[1] = std::thread([this] { preprocess_loop(); });
  threads_[2] = std::thread([this] { track_loop(); });
}

void Pipeline::request_stop() noexcept {
  stop_.store(true, std::memory_order_release);
  a_free_wakeup_.notify();
  a_wakeup_.notify();
}

void Pipeline::join() {
  for (auto& t : threads_)
    if (t.joinable()) t.join();
}

std::array<std::uint64_t, kNumThreads> Pipeline::heartbeats() const noexcept {
  std::array<std::uint64_t, kNumThreads> h{};
  for (std::size_t i = 0; i < kNumThreads; ++i) h[i] = heartbeats_[i].load(std::memory_order_relaxed);
  return h;
}

void Pipeline::set_stalled(Thread t, bool on) noexcept { stall_[static_cast<std::size_t>(t)].store(on); }

bool Pipeline::stalled(Thread t) noexcept {
  bool was = false;
  while (stall_[static_cast<std::size_t>(t)].load(std::memory_order_relaxed) && !stop_.load(std::memory_order_relaxed)) {
    was = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // no heartbeat while stalled
  }
  return was;
}

void Pipeline::apply_config(const DaemonConfig& config, const std::string& config_hash) {
  {
    std::lock_guard<std::mutex> lock(config_mutex_);
    live_config_ = std::make_shared<const LiveConfig>(LiveConfig{config, config_hash});
  }
  config_generation_.fetch_add(1, std::memory_order_release);
}

std::shared_ptr<const Pipeline::LiveConfig> Pipeline::pending_config(std::uint64_t& seen_generation) {
  const std::uint64_t g = config_generation_.load(std::memory_order_acquire);
  if (g == seen_generation) return nullptr;
  seen_generation = g;
  std::lock_guard<std::mutex> lock(config_mutex_);
  return live_config_;
}

Pipeline::Status Pipeline::status() const noexcept {
  Status s;
  s.fps = status_fps_.load(std::memory_order_relaxed);
  s.latency_ms = status_latency_ms_.load(std::memory_order_relaxed);
  s.tracks = status_tracks_.load(std::memory_order_relaxed);
  s.frames_processed = frames_processed_.load(std::memory_order_relaxed);
  s.deadline_misses = deadline_misses_.load(std::memory_order_relaxed);
  s.sensor_state = status_state_.load(std::memory_order_relaxed);
  s.mounting_drift_events = mounting_drift_events_.load(std::memory_order_relaxed);
  s.mounting_tilt_deg = mounting_tilt_deg_.load(std::memory_order_relaxed);
  s.mounting_height_offset_m = mounting_height_offset_m_.load(std::memory_order_relaxed);
  return s;
}

std::uint64_t Pipeline::frames_assembled() const noexcept {
  return source_->counters().frames_assembled.load(std::memory_order_relaxed);
}

namespace {
const char* family_name(SensorFamily f) noexcept {
  switch (f) {
    case SensorFamily::kOuster: return "ouster";
    case SensorFamily::kVelodyne: return "velodyne";
    case SensorFamily::kHesai: return "hesai";
  }
  return "?";
}
}  // namespace

std::string Pipeline::no_frame_reason() const {
  const IngestCounters& c = source_->counters();
  const std::uint64_t received = c.packets_received.load(std::memory_order_relaxed);
  const auto looks_like = [](std::uint32_t bytes) {
    const std::string guess = sensor_of_packet_size(bytes);
    return std::to_string(bytes) + "-byte packets" +
           (guess.empty() ? std::string(": no supported sensor sends that size") : ": this looks like " + guess);
  };
  if (received == 0) {
    const std::uint64_t other = c.packets_other_port.load(std::memory_order_relaxed);
    if (other == 0) return "no packet received (check source.port, the network and the sensor's destination address)";
    return "no packet to source.port " + std::to_string(config_.source.port) + ", " + std::to_string(other) +
           " to other ports (the last to port " + std::to_string(c.last_other_port.load(std::memory_order_relaxed)) + ", " +
           looks_like(c.last_other_bytes.load(std::memory_order_relaxed)) + "; source.family is " +
           family_name(config_.source.family) + ")";
  }
  std::string why = std::to_string(received) + " packets received, none assembled into a frame";
  std::string refused;
  for (std::size_t i = 0; i < kNumRefusalReasons; ++i) {
    const std::uint64_t n = c.packets_refused[i].load(std::memory_order_relaxed);
    if (n > 0)
      refused += std::string(refused.empty() ? "" : ", ") + refusal_name(static_cast<RefusalReason>(i)) + " " + std::to_string(n);
  }
  if (refused.empty()) return why;
  why += "; refused: " + refused;
  why += "; " + looks_like(c.last_refused_bytes.load(std::memory_order_relaxed)) + "; source.family is " +
         family_name(config_.source.family);
  return why;
}

// ---------------------------------------------------------------- ingest ---

void Pipeline::ingest_loop() {
  name_thread("rt-ingest");
  set_realtime("rt-ingest", config_.pipeline.realtime_priority);
  std::uint64_t seq = 0;
  Frame* frame = nullptr;
  Frame spare;               // read into when no buffer is free (the frame is shed)
  bool damage_said = false;  // a damaged capture is logged once
  spare.points.reserve(frames_.front()->points.capacity());
  while (!stop_.load(std::memory_order_acquire)) {
    beat(Thread::kIngest);
    stalled(Thread::kIngest);
    if (frame == nullptr && !a_free_.pop(frame)) {
      if (shedding_ == Shedding::kNone) {
        const auto epoch = a_free_wakeup_.epoch();
        if (!a_free_.pop(frame)) {
          a_free_wakeup_.wait(epoch, kIdleWait);
          continue;
        }
      }
    }
    Frame& target = frame != nullptr ? *frame : spare;
    const SourceStatus st = source_->next(target, std::chrono::milliseconds(100));
    if (!damage_said && source_->counters().damaged_at_byte.load(std::memory_order_relaxed) >= 0) {
      damage_said = true;
      spdlog::warn("{}: damaged at {}; every frame before it is processed", source_description_, source_->damage());
    }
    if (st == SourceStatus::kEnd) break;
    if (st == SourceStatus::kTimeout) continue;
    target.seq = ++seq;
    if (frame == nullptr) {
      frames_shed_.fetch_add(1, std::memory_order_relaxed);  // the consumer holds every buffer
      continue;
    }
    frame->ready_host_ns = realtime_ns();
    a_full_.push(frame);  // cannot fail: the ring holds every buffer
    frame = nullptr;
    a_wakeup_.notify();
  }
  // A buffer still held stays unused: only the consumer may push to a_free_.
  ingest_done_.store(true, std::memory_order_release);
  a_wakeup_.notify();
  finished_threads_.fetch_add(1, std::memory_order_acq_rel);
}

// ------------------------------------------------------------ preprocess ---

void Pipeline::preprocess_loop() {
  name_thread("rt-preprocess");
  set_realtime("rt-preprocess", config_.pipeline.realtime_priority);
  Preprocessor pre(config_.mounting, config_.preprocess, max_points_);
  load_background(pre.background());
  std::int64_t last_save_ns = 0;
  bool save_failed = false;
  std::uint64_t generation = 0;
  TrackInput* out = nullptr;
  // Drift of the mounting (mounting.drift_check_s): one frame's ground now and then.
  const auto drift_period_ns = static_cast<std::int64_t>(config_.mounting.drift_check_s * 1e9);
  calibrate::DriftMonitor drift(config_.mounting, calibrate::GroundFitOptions{}, config_.mounting.drift_tilt_deg,
                                config_.mounting.drift_height_m);
  std::int64_t next_drift_ns = 0;
  for (;;) {
    beat(Thread::kPreprocess);
    stalled(Thread::kPreprocess);
    if (auto c = pending_config(generation)) pre.reconfigure(c->config.mounting, c->config.preprocess);

    const auto epoch = a_wakeup_.epoch();
    Frame* frame = nullptr;
    if (!a_full_.pop(frame)) {
      if (ingest_done_.load(std::memory_order_acquire) && a_full_.empty()) break;
      a_wakeup_.wait(epoch, kIdleWait);
      continue;
    }
    const std::int64_t popped = realtime_ns();
    if (shedding_ == Shedding::kFreshest) {
      for (Frame* newer = nullptr; a_full_.pop(newer);) {  // freshest wins
        a_free_.push(frame);
        frames_shed_.fetch_add(1, std::memory_order_relaxed);
        frame = newer;
      }
    }
    // Wait for the tracking stage to return a buffer. Meanwhile keep taking
    // the newest input, so the ingest side never runs out of buffers and the
    // freshest frame is the one processed next.
    while (out == nullptr && !b_free_.pop(out)) {
      const auto e = a_wakeup_.epoch();
      if (b_free_.pop(out)) break;
      if (shedding_ == Shedding::kFreshest) {
        for (Frame* newer = nullptr; a_full_.pop(newer);) {
          a_free_.push(frame);
          frames_shed_.fetch_add(1, std::memory_order_relaxed);
          frame = newer;
        }
      }
      beat(Thread::kPreprocess);
      a_wakeup_.wait(e, kIdleWait);  // woken by new input and by returned buffers alike
    }
    const std::int64_t start = realtime_ns();
    out->seq = frame->seq;
    out->stamp_ns = frame->stamp_ns;
    out->completeness = frame->completeness;
    out->timing = {};
    out->timing.sensor_stamp_ns = frame->stamp_ns;
    out->timing.last_packet_ns = frame->last_packet_host_ns;
    out->timing.reference_ns = deadline_reference(*frame);
    out->timing.ready_ns = frame->ready_host_ns;
    out->timing.popped_ns = popped;
    out->timing.preprocess_start_ns = start;
    if (drift_period_ns > 0 && frame->stamp_ns >= next_drift_ns) {
      next_drift_ns = frame->stamp_ns + drift_period_ns;
      const auto c = drift.check(frame->points);
      if (c.fitted) {
        mounting_tilt_deg_.store(c.tilt_deg, std::memory_order_relaxed);
        mounting_height_offset_m_.store(c.height_m, std::memory_order_relaxed);
      }
      mounting_drift_events_.store(drift.events(), std::memory_order_relaxed);
      if (c.changed && c.drifted) {
        spdlog::warn(
            "mounting drifted: the ground is tilted {:.2f} deg and {:+.3f} m off the configured mounting "
            "(median of the last checks): a knock or a sagging pole? level again (roadside-calibrate)",
            c.median_tilt_deg, c.median_height_m);
      } else if (c.changed) {
        spdlog::info("mounting back within the drift limits: ground tilted {:.2f} deg, {:+.3f} m", c.median_tilt_deg,
                     c.median_height_m);
      }
    }
    pre.process(frame->points, out->points, out->stats, frame->stamp_ns,
                pre.background().enabled() ? &out->background_points : nullptr);
    out->background = pre.background().status();
    out->timing.preprocess_end_ns = realtime_ns();
    const double save_period = config_.preprocess.background.save_period_s;
    if (pre.background().enabled() && save_period > 0.0) {
      if (last_save_ns == 0) last_save_ns = out->timing.preprocess_end_ns;
      if (static_cast<double>(out->timing.preprocess_end_ns - last_save_ns) * 1e-9 >= save_period) {
        save_background(pre.background(), save_failed);  // a few ms, once in save_period_s
        last_save_ns = realtime_ns();
      }
    }
    a_free_.push(frame);
    a_free_wakeup_.notify();

    b_full_.push(out);  // cannot fail: the ring holds every buffer
    out = nullptr;
    b_wakeup_.notify();
  }
  if (pre.background().enabled() && pre.background().frames_seen() > 0) save_background(pre.background(), save_failed);
  // A buffer still held stays unused: only the tracking stage may push to b_free_.
  preprocess_done_.store(true, std::memory_order_release);
  b_wakeup_.notify();
  finished_threads_.fetch_add(1, std::memory_order_acq_rel);
}

void Pipeline::load_background(BackgroundModel& model) const {
  const std::string& dir = config_.preprocess.background.state_dir;
  if (!model.enabled()) return;
  if (dir.empty()) {
    spdlog::info("background model: learning; not saved (preprocess.background.state_dir is empty)");
    return;
  }
  std::string message;
  if (model.load(dir, message)) {
    spdlog::info("background model: loaded {} ({} cells learned, {} frames)", BackgroundModel::file_path(dir),
                 model.learned_cells(), model.frames_seen());
  } else if (!message.empty()) {
    spdlog::warn("background model: {}", message);
  } else {
    spdlog::info("background model: learning (no saved model in {})", dir);
  }
}

void Pipeline::load_learned_lanes(LearnedLanes& lanes) const {
  const LearnedLanesConfig& c = config_.tracking.learned_lanes;
  if (!c.enabled) return;
  if (c.file.empty()) {
    spdlog::info("learned lanes: learning; not saved (tracking.learned_lanes.file is empty)");
    return;
  }
  std::string message;
  if (lanes.load(c.file, message)) {
    spdlog::info("learned lanes: loaded {} ({} cells learned, {} votes)", c.file, lanes.learned_cells(), lanes.votes());
  } else if (!message.empty()) {
    spdlog::warn("learned lanes: {}: {}", c.file, message);
  } else {
    spdlog::info("learned lanes: learning (nothing saved in {} yet)", c.file);
  }
}

void Pipeline::save_learned_lanes(const LearnedLanes& lanes, bool& failed_before) const {
  const std::string& file = config_.tracking.learned_lanes.file;
  if (file.empty()) return;
  std::string error;
  if (lanes.save(file, error)) {
    if (failed_before) spdlog::info("learned lanes: saved to {} again", file);
    failed_before = false;
  } else if (!failed_before) {
    spdlog::warn("learned lanes: not saved: {}", error);
    failed_before = true;
  }
}

void Pipeline::load_held_tracks_into(Tracker& tracker) const {
  const std::string& dir = config_.preprocess.background.state_dir;
  if (!config_.preprocess.background.enabled || dir.empty()) return;
  std::vector<Tracker::HeldTrack> held;
  std::string message;
  if (load_held_tracks(dir, config_.mounting, held, message)) {
    if (!held.empty()) spdlog::info("background model: {} tracks held by the background restored", held.size());
    tracker.restore_held(held);
  } else if (!message.empty()) {
    spdlog::warn("background model: {}", message);
  }
}

void Pipeline::save_held(const Tracker& tracker) const {
  const std::string& dir = config_.preprocess.background.state_dir;
  if (dir.empty()) return;
  std::vector<Tracker::HeldTrack> held;
  tracker.held_tracks(held);
  std::string error;
  if (!save_held_tracks(dir, config_.mounting, held, error)) spdlog::warn("background model: held tracks not saved: {}", error);
}

void Pipeline::save_background(const BackgroundModel& model, bool& failed_before) const {
  const std::string& dir = config_.preprocess.background.state_dir;
  if (dir.empty()) return;
  std::string error;
  if (model.save(dir, error)) {
    if (failed_before) spdlog::info("background model: saved to {} again", BackgroundModel::file_path(dir));
    failed_before = false;
  } else if (!failed_before) {
    spdlog::warn("background model: not saved: {}", error);
    failed_before = true;
  }
}

// -------------------------------------------------------------- tracking ---

SensorState Pipeline::evaluate_sensor_state(std::int64_t now_ns, std::string& detail) noexcept {
  TrackState& ts = *track_;
  const IngestCounters& c = source_->counters();
  const auto timeout_ns = static_cast<std::int64_t>(ts.config.pipeline.no_data_timeout_s * 1e9);
  const std::int64_t last_packet = c.last_packet_host_ns.load(std::memory_order_relaxed);
  const std::uint64_t assembled = c.frames_assembled.load(std::memory_order_relaxed);
  if (assembled != ts.prev_frames_assembled) {
    ts.prev_frames_assembled = assembled;
    ts.last_frame_assembled_ns = now_ns;
  }
  if (last_packet == 0 || now_ns - last_packet > timeout_ns) {
    detail = last_packet == 0 ? "no packet received yet" : "no packet for longer than the timeout";
    return SensorState::kNoData;
  }
  if (ts.last_frame_assembled_ns == 0 || now_ns - ts.last_frame_assembled_ns > timeout_ns) {
    detail = "packets arrive but no frame completes";
    return SensorState::kStale;
  }
  const std::uint64_t degraded_events =
      c.frames_incomplete.load(std::memory_order_relaxed) + c.refused_total() + frames_shed_.load(std::memory_order_relaxed);
  if (degraded_events != ts.prev_degraded_events) {
    ts.prev_degraded_events = degraded_events;
    ts.last_degraded_ns = now_ns;
  }
  // Degraded while any of those counts grew within the last diagnostics period
  // (at least 1 s), so the state does not flap between two samples.
  const auto hold_ns = static_cast<std::int64_t>(std::max(1.0, ts.config.dds.diagnostics_period_s) * 1e9);
  if (ts.last_degraded_ns != 0 && now_ns - ts.last_degraded_ns < hold_ns) {
    detail = "incomplete frames, refused packets or shed frames in the last period";
    return SensorState::kDegraded;
  }
  detail.clear();
  return SensorState::kOk;
}

void Pipeline::publish_diagnostics(std::int64_t now_ns, SensorState state, const std::string& detail) {
  TrackState& ts = *track_;
  const IngestCounters& c = source_->counters();
  DiagnosticsSnapshot d;
  d.stamp_ns = now_ns;
  d.sensor_state = state;
  d.sensor_detail = detail;
  d.packets_received = c.packets_received.load(std::memory_order_relaxed);
  d.packets_dropped = c.packets_dropped.load(std::memory_order_relaxed);
  for (std::size_t i = 0; i < kNumRefusalReasons; ++i) d.refused[i] = c.packets_refused[i].load(std::memory_order_relaxed);
  d.frames_assembled = c.frames_assembled.load(std::memory_order_relaxed);
  d.frames_incomplete = c.frames_incomplete.load(std::memory_order_relaxed);
  d.frames_processed = frames_processed_.load(std::memory_order_relaxed);
  d.frames_shed = frames_shed_.load(std::memory_order_relaxed);
  d.deadline_misses = deadline_misses_.load(std::memory_order_relaxed);
  d.deadline_ms = ts.config.pipeline.deadline_ms;
  for (std::size_t i = 0; i < kNumStages; ++i) d.stages[i] = ts.stages[i].summary();
  d.end_to_end = ts.end_to_end.summary();
  d.points_input = ts.last_pre.input;
  d.points_after_range = ts.last_pre.after_range;
  d.points_after_ground = ts.last_pre.after_ground;
  d.points_after_static = ts.last_pre.after_static;
  d.points_after_voxel = ts.last_pre.after_voxel;
  d.points_after_background = ts.last_pre.after_background;
  d.background = ts.last_background;
  if (d.background.state != BackgroundState::kOff && ts.last_background_ns != 0 &&
      static_cast<double>(now_ns - ts.last_background_ns) * 1e-9 > ts.config.preprocess.background.stale_s) {
    d.background.state = BackgroundState::kStale;  // no frame for stale_s
  }
  const LearnedLanes& lanes = ts.tracker.learned_lanes();
  d.lanes_learned_cells = static_cast<std::uint32_t>(lanes.learned_cells());
  d.lanes_votes = lanes.votes();
  d.lanes_state = !ts.config.tracking.learned_lanes.enabled ? "off" : d.lanes_learned_cells > 0 ? "ready" : "learning";
  d.clusters = ts.last_track.clusters;
  d.tracks = ts.last_track.tracks;
  d.tracks_confirmed = ts.last_track.confirmed;
  d.measurement_cases = ts.measurement_cases;
  const ProcessUsage u = read_process_usage();
  if (ts.prev_diag_ns != 0 && now_ns > ts.prev_diag_ns) {
    const double wall = static_cast<double>(now_ns - ts.prev_diag_ns) * 1e-9;
    d.cpu_percent = 100.0 * (u.cpu_seconds - ts.prev_cpu_s) / wall;
    status_fps_.store(static_cast<double>(d.frames_processed - ts.prev_frames) / wall, std::memory_order_relaxed);
  }
  ts.prev_diag_ns = now_ns;
  ts.prev_cpu_s = u.cpu_seconds;
  ts.prev_frames = d.frames_processed;
  d.rss_bytes = u.rss_bytes;
  d.uptime_s = static_cast<double>(now_ns - start_ns_) * 1e-9;
  d.version = version_;
  d.config_hash = ts.config_hash;
  d.recording_error = sink_.recording_error();
  if (d.sensor_state != ts.state) {
    spdlog::info("sensor state {} -> {}{}{}", sensor_state_name(ts.state), sensor_state_name(d.sensor_state),
                 detail.empty() ? "" : ": ", detail);
  }
  ts.state = d.sensor_state;
  status_state_.store(d.sensor_state, std::memory_order_relaxed);
  sink_.publish_diagnostics(d);
}

void Pipeline::track_loop() {
  name_thread("rt-track");
  set_realtime("rt-track", config_.pipeline.realtime_priority);
  TrackState& ts = *track_;
  std::uint64_t generation = 0;
  std::string detail;
  {
    const std::int64_t now = realtime_ns();
    const SensorState st = evaluate_sensor_state(now, detail);
    publish_diagnostics(now, st, detail);
  }
  ts.next_diag_ns = realtime_ns() + static_cast<std::int64_t>(ts.config.dds.diagnostics_period_s * 1e9);
  ts.tracker.set_mounting(ts.config.mounting);
  load_learned_lanes(ts.tracker.learned_lanes());
  std::int64_t last_lanes_save_ns = realtime_ns();
  bool lanes_save_failed = false;
  load_held_tracks_into(ts.tracker);
  std::int64_t last_held_save_ns = realtime_ns();
  for (;;) {
    beat(Thread::kTrack);
    stalled(Thread::kTrack);
    if (auto c = pending_config(generation)) {
      ts.tracker.reconfigure(c->config.detection, c->config.tracking);
      ts.tracker.set_view(view_limits(c->config));
      ts.tracker.set_mounting(c->config.mounting);
      ts.config = c->config;
      ts.config_hash = c->hash;
    }
    std::int64_t now = realtime_ns();
    // Diagnostics at the period, and at once on a change of sensor state.
    const SensorState state = evaluate_sensor_state(now, detail);
    if (now >= ts.next_diag_ns || state != ts.state) {
      publish_diagnostics(now, state, detail);
      ts.next_diag_ns = now + static_cast<std::int64_t>(ts.config.dds.diagnostics_period_s * 1e9);
    }

    const auto epoch = b_wakeup_.epoch();
    TrackInput* in = nullptr;
    if (!b_full_.pop(in)) {
      if (preprocess_done_.load(std::memory_order_acquire) && b_full_.empty()) break;
      b_wakeup_.wait(epoch, kIdleWait);
      continue;
    }
    if (shedding_ == Shedding::kFreshest) {
      for (TrackInput* newer = nullptr; b_full_.pop(newer);) {
        b_free_.push(in);
        frames_shed_.fetch_add(1, std::memory_order_relaxed);
        in = newer;
      }
    }

    // A repeated stamp is the same frame delivered twice: skip it. Steps back
    // in time and large jumps are the tracker's rule (TrackingConfig::max_dt:
    // the tracks are reset), so no negative or huge dt reaches the filters.
    if (ts.last_stamp_ns != 0 && in->stamp_ns == ts.last_stamp_ns) {
      frames_shed_.fetch_add(1, std::memory_order_relaxed);
      b_free_.push(in);
      a_wakeup_.notify();
      continue;
    }
    FrameTiming& t = in->timing;
    t.track_start_ns = realtime_ns();
    ts.list.frame_seq = in->seq;
    ts.tracker.set_background(&in->background_points);
    ts.tracker.step(in->points, in->stamp_ns, ts.list, ts.last_track);
    ts.tracker.set_background(nullptr);
    for (std::size_t i = 0; i < kNumMeasurementCases; ++i) ts.measurement_cases[i] += ts.last_track.cases[i];
    if (ts.last_track.time_resets != 0) {
      spdlog::warn("sensor time stepped by {:.3f} s: tracks reset", static_cast<double>(in->stamp_ns - ts.last_stamp_ns) * 1e-9);
    }
    ts.list.sensor_stamp_ns = in->stamp_ns;
    ts.last_stamp_ns = in->stamp_ns;
    ts.georef.apply(ts.list);
    t.track_end_ns = realtime_ns();
    sink_.publish_objects(ts.list, in->points, t);
    t.publish_end_ns = realtime_ns();
    if (ts.traffic.enabled()) {
      ts.traffic.step(ts.list);
      if (!ts.traffic.stats().empty() || !ts.traffic.events().empty()) sink_.publish_traffic(ts.traffic);
    }
    ts.last_pre = in->stats;
    ts.last_background = in->background;
    ts.last_background_ns = t.publish_end_ns;

    ts.stages[static_cast<std::size_t>(Stage::kPreprocess)].add(ms_between(t.preprocess_start_ns, t.preprocess_end_ns));
    ts.stages[static_cast<std::size_t>(Stage::kTrack)].add(ms_between(t.track_start_ns, t.track_end_ns));
    ts.stages[static_cast<std::size_t>(Stage::kPublish)].add(ms_between(t.track_end_ns, t.publish_end_ns));
    const double e2e = ms_between(t.reference_ns, t.publish_end_ns);
    ts.end_to_end.add(e2e);
    status_latency_ms_.store(e2e, std::memory_order_relaxed);
    status_tracks_.store(ts.last_track.tracks, std::memory_order_relaxed);
    frames_processed_.fetch_add(1, std::memory_order_relaxed);
    if (e2e > ts.config.pipeline.deadline_ms) {
      deadline_misses_.fetch_add(1, std::memory_order_relaxed);
      ++ts.misses_since_log;
      const auto period_ns = static_cast<std::int64_t>(ts.config.log.rate_limit_s * 1e9);
      if (t.publish_end_ns - ts.last_deadline_log_ns >= period_ns) {
        // Where the time went, so that a rare late frame can be traced to its stage.
        spdlog::warn(
            "frame {} took {:.1f} ms, over the {:.0f} ms deadline ({} misses since the last report): "
            "to last packet {:.1f}, assembly {:.1f}, queued {:.1f}, buffer wait {:.1f}, preprocess {:.1f}, handover {:.1f}, "
            "track {:.1f}, publish {:.1f} ms",
            in->seq, e2e, ts.config.pipeline.deadline_ms, ts.misses_since_log, ms_between(t.reference_ns, t.last_packet_ns),
            ms_between(t.last_packet_ns, t.ready_ns), ms_between(t.ready_ns, t.popped_ns),
            ms_between(t.popped_ns, t.preprocess_start_ns), ms_between(t.preprocess_start_ns, t.preprocess_end_ns),
            ms_between(t.preprocess_end_ns, t.track_start_ns), ms_between(t.track_start_ns, t.track_end_ns),
            ms_between(t.track_end_ns, t.publish_end_ns));
        ts.last_deadline_log_ns = t.publish_end_ns;
        ts.misses_since_log = 0;
      }
    }
    b_free_.push(in);
    a_wakeup_.notify();  // the preprocess stage may be waiting for this buffer
    const double save_period = config_.preprocess.background.save_period_s;
    if (config_.preprocess.background.enabled && save_period > 0.0 &&
        static_cast<double>(t.publish_end_ns - last_held_save_ns) * 1e-9 >= save_period) {
      save_held(ts.tracker);  // a few tracks, once in save_period_s
      last_held_save_ns = realtime_ns();
    }
    const double lanes_period = ts.config.tracking.learned_lanes.save_period_s;
    if (ts.config.tracking.learned_lanes.enabled && lanes_period > 0.0 &&
        static_cast<double>(t.publish_end_ns - last_lanes_save_ns) * 1e-9 >= lanes_period) {
      save_learned_lanes(ts.tracker.learned_lanes(), lanes_save_failed);  // once in save_period_s, after the frame
      last_lanes_save_ns = realtime_ns();
    }
  }
  if (ts.traffic.enabled()) {  // the end of the source: the open intervals close
    ts.traffic.flush();
    if (!ts.traffic.stats().empty()) sink_.publish_traffic(ts.traffic);
  }
  if (ts.config.tracking.learned_lanes.enabled && ts.tracker.learned_lanes().votes() > 0) {
    save_learned_lanes(ts.tracker.learned_lanes(), lanes_save_failed);
  }
  if (config_.preprocess.background.enabled) save_held(ts.tracker);
  {
    const std::int64_t now = realtime_ns();
    const SensorState st = evaluate_sensor_state(now, detail);
    publish_diagnostics(now, st, detail);
  }
  finished_threads_.fetch_add(1, std::memory_order_acq_rel);
}

}  // namespace rt
