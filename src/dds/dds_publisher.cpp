#include "dds/dds_publisher.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstring>
#include <mutex>

#include <spdlog/spdlog.h>

#include "dds/dds_domain.hpp"
#include "dds/serdata_pool.hpp"
#include "dds/traffic_fields.hpp"
#include "roadside.h"

namespace rt {
namespace {

template <std::size_t N> void copy_string(char (&dst)[N], const std::string& src) noexcept {
  const std::size_t n = std::min(src.size(), N - 1);
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

void to_dds(const TrackedObject& o, roadside_TrackedObject& d) noexcept {
  d.track_id = o.id;
  std::copy(o.state.begin(), o.state.end(), d.state);
  std::copy(o.covariance.begin(), o.covariance.end(), d.covariance);
  d.z = o.z;
  d.length = o.dims[0];
  d.width = o.dims[1];
  d.height = o.dims[2];
  d.length_std = o.dims_std[0];
  d.width_std = o.dims_std[1];
  d.height_std = o.dims_std[2];
  d.existence = o.existence;
  std::copy(o.class_smoothed.begin(), o.class_smoothed.end(), d.class_probs);
  d.object_class = static_cast<roadside_ObjectClass>(o.object_class);
  d.age = o.age_s;
  d.time_since_update = o.since_update_s;
  d.num_points = o.num_points;
  d.map_x = o.map_x;
  d.map_y = o.map_y;
  d.map_yaw = o.map_yaw;
  d.latitude_deg = o.lat;
  d.longitude_deg = o.lon;
  d.confirmed = o.confirmed;
}

void to_dds(const TrackSnapshot& t, roadside_TrackSnapshot& d) noexcept { snapshot_fields(t, d, kToIdl); }

template <std::size_t N> void copy_cstr(char (&dst)[N], const char* src) noexcept {
  std::size_t n = 0;
  while (n + 1 < N && src[n] != '\0') {
    dst[n] = src[n];
    ++n;
  }
  dst[n] = '\0';
}

roadside_LatencyStats to_dds(const LatencySummary& l) noexcept { return {l.last_ms, l.mean_ms, l.p99_ms}; }

std::int64_t steady_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::int64_t period_ns(double seconds) noexcept { return static_cast<std::int64_t>(seconds * 1e9); }

}  // namespace

// The refusals of one writer, for its listener (a Cyclone thread).
struct DdsPublisher::RefusalLog {
  DdsPublisher* owner = nullptr;
  std::string topic;
  std::mutex mutex;
  bool logged = false;
  std::int64_t last_log_ns = 0;         // steady clock
  std::uint64_t unreported = 0;         // refused since the last line
  std::uint64_t total = 0;              // refused since start
  std::atomic<dds_entity_t> writer{0};  // set by the first refusal
};

void DdsPublisher::on_reader_refused(dds_entity_t writer, dds_offered_incompatible_qos_status_t status, void* arg) {
  RefusalLog& log = *static_cast<RefusalLog*>(arg);
  const std::uint64_t refused = status.total_count_change;
  if (refused == 0 || status.last_policy_id == DDS_PARTITION_QOS_POLICY_ID) return;
  log.writer.store(writer, std::memory_order_relaxed);
  log.owner->note_refused_readers(log);
  std::lock_guard<std::mutex> lock(log.mutex);
  log.unreported += refused;
  log.total += refused;
  const std::int64_t now = steady_ns();
  if (log.logged && now - log.last_log_ns < log.owner->log_period_ns_.load(std::memory_order_relaxed)) return;
  const bool type = status.last_policy_id == DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID;
  spdlog::warn(
      "dds: refused a reader of {}: incompatible QoS policy {}{} (refusals: {} since the last report, {} "
      "since start; docs/dds-interface.md)",
      log.topic, qos_policy_name(status.last_policy_id), type ? ", its type is not the one of idl/roadside.idl" : "",
      log.unreported, log.total);
  log.logged = true;
  log.last_log_ns = now;
  log.unreported = 0;
}

namespace {

// A reader's partitions overlap the writers' default partition ("").
bool in_default_partition(const dds_qos_t* qos) noexcept {
  std::uint32_t n = 0;
  char** names = nullptr;
  if (qos == nullptr || !dds_qget_partition(qos, &n, &names) || n == 0) return true;
  bool found = false;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (names[i][0] == '\0') found = true;
    dds_free(names[i]);
  }
  dds_free(names);
  return found;
}

}  // namespace

// The readers of the writer's topic (DCPSSubscription) in its partition that
// it has not matched are the ones it refused: each is noted once by its GUID,
// however often Cyclone reports it again.
void DdsPublisher::note_refused_readers(RefusalLog& log) const noexcept {
  const dds_entity_t writer = log.writer.load(std::memory_order_relaxed);
  if (writer <= 0 || subscriptions_reader_ <= 0) return;
  std::lock_guard<std::mutex> lock(readers_mutex_);
  dds_instance_handle_t matched[kMaxMatchedReaders];
  const dds_return_t n_matched = dds_get_matched_subscriptions(writer, matched, kMaxMatchedReaders);
  if (n_matched < 0 || static_cast<std::size_t>(n_matched) > kMaxMatchedReaders) return;
  void** samples = subscription_samples_.data();
  std::fill(subscription_samples_.begin(), subscription_samples_.end(), nullptr);  // Cyclone lends them
  const auto batch = subscription_samples_.size();
  const dds_return_t n =
      dds_read(subscriptions_reader_, samples, subscription_infos_.data(), batch, static_cast<std::uint32_t>(batch));
  if (n < 0) return;
  for (dds_return_t i = 0; i < n; ++i) {
    const auto& info = subscription_infos_[static_cast<std::size_t>(i)];
    const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
    if (!info.valid_data || info.instance_state != DDS_IST_ALIVE || ep->topic_name == nullptr || log.topic != ep->topic_name ||
        !in_default_partition(ep->qos))
      continue;
    if (std::find(matched, matched + n_matched, info.instance_handle) != matched + n_matched) continue;
    const auto same = [&](const dds_guid_t& g) { return std::memcmp(g.v, ep->key.v, sizeof g.v) == 0; };
    if (std::none_of(refused_readers_.begin(), refused_readers_.end(), same) &&
        refused_readers_.size() < refused_readers_.capacity())
      refused_readers_.push_back(ep->key);
  }
  (void)dds_return_loan(subscriptions_reader_, samples, n);
}

std::uint64_t DdsPublisher::reader_refusal_reports() const noexcept {
  std::uint64_t total = 0;
  for (const auto& log : refusal_logs_) {
    std::lock_guard<std::mutex> lock(log->mutex);
    total += log->total;
  }
  return total;
}

std::uint64_t DdsPublisher::reader_refusals() const noexcept {
  // A reader refused before Cyclone showed it in DCPSSubscription is noted here, at the next check.
  for (const auto& log : refusal_logs_) note_refused_readers(*log);
  std::lock_guard<std::mutex> lock(readers_mutex_);
  return refused_readers_.size();
}

void DdsPublisher::set_log_period(double seconds) noexcept {
  log_period_ns_.store(period_ns(seconds), std::memory_order_relaxed);
}

DdsPublisher::DdsPublisher(const DdsConfig& config, const std::string& node_id, std::size_t max_objects, double log_period_s,
                           bool traffic)
    : log_period_ns_(period_ns(log_period_s)), node_id_(node_id), objects_buf_(max_objects) {
  participant_ = create_participant(config.domain_id, config.security);
  refused_readers_.reserve(kMaxRefusedReaders);
  subscription_samples_.assign(kMaxKnownReaders, nullptr);
  subscription_infos_.resize(kMaxKnownReaders);
  subscriptions_reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  dds_entity_t objects_topic = 0;
  const auto make_writer = [&](const dds_topic_descriptor_t* desc, const std::string& name, dds_qos_t* qos,
                               dds_entity_t* topic_out = nullptr) {
    const dds_entity_t topic =
        dds_check(dds_create_topic(participant_, desc, name.c_str(), qos, nullptr), "creating topic " + name);
    auto log = std::make_unique<RefusalLog>();
    log->owner = this;
    log->topic = name;
    dds_listener_t* listener = dds_create_listener(log.get());
    dds_lset_offered_incompatible_qos(listener, &DdsPublisher::on_reader_refused);
    const dds_entity_t w = dds_create_writer(participant_, topic, qos, listener);
    dds_delete_listener(listener);
    dds_check(w, "creating writer " + name);
    refusal_logs_.push_back(std::move(log));
    dds_delete_qos(qos);
    if (topic_out != nullptr) *topic_out = topic;
    return w;
  };
  objects_writer_ = make_writer(&roadside_ObjectList_desc, config.objects_topic, objects_qos(), &objects_topic);
  diagnostics_writer_ = make_writer(&roadside_Diagnostics_desc, config.diagnostics_topic, diagnostics_qos());
  if (config.publish_points) {
    points_writer_ = make_writer(&roadside_PointCloudDebug_desc, config.points_topic, points_qos());
  }
  if (traffic) {
    zone_stats_writer_ = make_writer(&roadside_ZoneStats_desc, config.zone_stats_topic, zone_stats_qos());
    events_writer_ = make_writer(&roadside_TrafficEvent_desc, config.events_topic, events_qos());
  }
  // The node's one instance per topic (key: sensor_id) stays registered for
  // the writer's lifetime. Otherwise a write that no reader keeps (none
  // matched, or none that needs the writer's history) drops the instance's
  // last reference: Cyclone frees it (ddsi_tkmap_instance_unref -> gcreq_new)
  // and the next write makes it again (ddsi_tkmap_find: a key serdata and the
  // instance): three heap allocations per write. Registering sends nothing.
  // A failure here only costs those allocations.
  roadside_ObjectList objects_key{};
  copy_string(objects_key.sensor_id, node_id_);
  (void)dds_register_instance(objects_writer_, &objects_instance_, &objects_key);
  roadside_Diagnostics diagnostics_key{};
  copy_string(diagnostics_key.sensor_id, node_id_);
  (void)dds_register_instance(diagnostics_writer_, &diagnostics_instance_, &diagnostics_key);
  if (points_writer_ > 0) {
    roadside_PointCloudDebug points_key{};
    copy_string(points_key.sensor_id, node_id_);
    (void)dds_register_instance(points_writer_, &points_instance_, &points_key);
  }
  // What is left of dds_write's allocations (a serdata, its CDR buffer
  // growing in 4 KB steps, the string key's own buffer: 3 + size/4 KB per
  // write, 2 for an empty list) goes with a pool of serdatas sized for the
  // longest list.
  objects_prototype_ = std::make_unique<roadside_ObjectList>();
  copy_string(objects_prototype_->sensor_id, node_id_);
  objects_prototype_->objects._buffer = objects_buf_.data();
  objects_prototype_->objects._length = static_cast<std::uint32_t>(objects_buf_.size());
  objects_prototype_->objects._maximum = static_cast<std::uint32_t>(objects_buf_.size());
  objects_prototype_->objects._release = false;
  objects_pool_ = std::make_unique<SerdataPool>(participant_, objects_topic, objects_writer_, roadside_ObjectList_desc.m_typename,
                                                objects_prototype_.get(), kObjectsPoolInitial, kObjectsPoolMax);
  if (!objects_pool_->active()) {
    spdlog::warn("dds: object lists are written with plain dds_write (heap allocations per write): {}",
                 objects_pool_->inactive_reason());
  }
}

DdsPublisher::~DdsPublisher() {
  objects_pool_.reset();  // before the writer goes (it lets go of the serdatas it holds)
  delete_participant(participant_);
}

std::uint64_t DdsPublisher::objects_fallback_writes() const noexcept { return objects_pool_->fallback_writes(); }
std::uint64_t DdsPublisher::objects_pooled_writes() const noexcept { return objects_pool_->pooled_writes(); }
std::size_t DdsPublisher::objects_pool_slots() const noexcept { return objects_pool_->slots(); }
std::string DdsPublisher::objects_pool_off_reason() const { return objects_pool_->inactive_reason(); }

bool DdsPublisher::publish_objects(const ObjectList& list, std::int64_t publish_ns, double latency_ms) noexcept {
  roadside_ObjectList msg{};
  copy_string(msg.sensor_id, node_id_);
  msg.frame_seq = list.frame_seq;
  msg.sensor_stamp_ns = list.sensor_stamp_ns;
  msg.publish_stamp_ns = publish_ns;
  msg.latency_ms = latency_ms;
  const std::size_t n = std::min(list.objects.size(), objects_buf_.size());
  if (n < list.objects.size()) ++objects_truncated_;
  for (std::size_t i = 0; i < n; ++i) to_dds(list.objects[i], objects_buf_[i]);
  msg.objects._buffer = objects_buf_.data();
  msg.objects._length = static_cast<std::uint32_t>(n);
  msg.objects._maximum = static_cast<std::uint32_t>(objects_buf_.size());
  msg.objects._release = false;
  const bool ok = objects_pool_->write(&msg) >= 0;
  if (!ok) ++write_errors_;
  return ok;
}

bool DdsPublisher::publish_diagnostics(const DiagnosticsSnapshot& d) noexcept {
  roadside_Diagnostics msg{};
  copy_string(msg.sensor_id, node_id_);
  msg.stamp_ns = d.stamp_ns;
  msg.sensor_state = static_cast<roadside_SensorState>(d.sensor_state);
  copy_string(msg.sensor_detail, d.sensor_detail);
  msg.packets_received = d.packets_received;
  msg.packets_dropped = d.packets_dropped;
  msg.packets_refused = d.refused_total();
  roadside_RefusalCount refusals[kNumRefusalReasons]{};
  for (std::size_t i = 0; i < kNumRefusalReasons; ++i) {
    copy_string(refusals[i].reason, refusal_name(static_cast<RefusalReason>(i)));
    refusals[i].count = d.refused[i];
  }
  msg.refusals = {kNumRefusalReasons, kNumRefusalReasons, refusals, false};
  msg.frames_assembled = d.frames_assembled;
  msg.frames_incomplete = d.frames_incomplete;
  msg.frames_processed = d.frames_processed;
  msg.frames_shed = d.frames_shed;
  msg.deadline_misses = d.deadline_misses;
  msg.deadline_ms = d.deadline_ms;
  roadside_StageLatency stages[kNumStages]{};
  for (std::size_t i = 0; i < kNumStages; ++i) {
    copy_string(stages[i].stage, stage_name(static_cast<Stage>(i)));
    stages[i].latency = to_dds(d.stages[i]);
  }
  msg.stages = {kNumStages, kNumStages, stages, false};
  msg.end_to_end = to_dds(d.end_to_end);
  msg.points_input = d.points_input;
  msg.points_after_range = d.points_after_range;
  msg.points_after_ground = d.points_after_ground;
  msg.points_after_static = d.points_after_static;
  msg.points_after_voxel = d.points_after_voxel;
  msg.clusters = d.clusters;
  msg.tracks = d.tracks;
  msg.tracks_confirmed = d.tracks_confirmed;
  msg.tracks_tentative = d.tracks >= d.tracks_confirmed ? d.tracks - d.tracks_confirmed : 0;
  msg.cpu_percent = d.cpu_percent;
  msg.rss_bytes = d.rss_bytes;
  msg.uptime_s = d.uptime_s;
  copy_string(msg.version, d.version);
  copy_string(msg.config_hash, d.config_hash);
  copy_string(msg.recording_error, d.recording_error);
  msg.reader_refusals = reader_refusals();
  roadside_CaseCount cases[kNumMeasurementCases]{};
  for (std::size_t i = 0; i < kNumMeasurementCases; ++i) {
    copy_string(cases[i].name, measurement_case_name(static_cast<MeasurementCase>(i)));
    cases[i].count = d.measurement_cases[i];
  }
  msg.measurement_cases = {kNumMeasurementCases, kNumMeasurementCases, cases, false};
  copy_string(msg.background_state, background_state_name(d.background.state));
  msg.background_age_s = d.background.age_s;
  msg.background_share = d.background.share;
  msg.points_after_background = d.points_after_background;
  copy_string(msg.lanes_state, d.lanes_state);
  msg.lanes_learned_cells = d.lanes_learned_cells;
  msg.lanes_votes = d.lanes_votes;
  const bool ok = dds_write(diagnostics_writer_, &msg) >= 0;
  if (!ok) ++write_errors_;
  return ok;
}

bool DdsPublisher::publish_points(const PointCloud& pts, std::uint64_t frame_seq, std::int64_t stamp_ns) noexcept {
  if (points_writer_ <= 0) return false;
  points_buf_.resize(pts.size() * 3);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    points_buf_[3 * i] = pts.x[i];
    points_buf_[3 * i + 1] = pts.y[i];
    points_buf_[3 * i + 2] = pts.z[i];
  }
  roadside_PointCloudDebug msg{};
  copy_string(msg.sensor_id, node_id_);
  msg.frame_seq = frame_seq;
  msg.sensor_stamp_ns = stamp_ns;
  msg.xyz = {static_cast<std::uint32_t>(points_buf_.size()), static_cast<std::uint32_t>(points_buf_.size()), points_buf_.data(),
             false};
  const bool ok = dds_write(points_writer_, &msg) >= 0;
  if (!ok) ++write_errors_;
  return ok;
}

bool DdsPublisher::publish_zone_stats(const ZoneStats& s, const char* frame) noexcept {
  if (zone_stats_writer_ <= 0) return false;
  roadside_ZoneStats msg{};
  copy_string(msg.sensor_id, node_id_);
  copy_cstr(msg.zone, s.name);
  msg.interval_s = static_cast<std::uint32_t>(std::lround(s.interval_s));
  copy_cstr(msg.kind, stats_kind_name(s.kind));
  copy_cstr(msg.frame, frame);
  zone_stats_fields(s, msg, kToIdl);
  const bool ok = dds_write(zone_stats_writer_, &msg) >= 0;
  if (!ok) ++write_errors_;
  return ok;
}

bool DdsPublisher::publish_event(const TrafficEvent& e, const char* frame) noexcept {
  if (events_writer_ <= 0) return false;
  roadside_TrafficEvent msg{};
  copy_string(msg.sensor_id, node_id_);
  msg.event_seq = ++event_seq_;
  copy_cstr(msg.kind, event_name(e.kind));
  msg.stamp_ns = e.stamp_ns;
  copy_cstr(msg.zone, e.zone_name);
  copy_cstr(msg.frame, frame);
  msg.x = e.x;
  msg.y = e.y;
  msg.value = e.value;
  to_dds(e.a, msg.first);
  if (e.has_b) to_dds(e.b, msg.second);
  msg.has_second = e.has_b;
  const bool ok = dds_write(events_writer_, &msg) >= 0;
  if (!ok) ++write_errors_;
  return ok;
}

}  // namespace rt
