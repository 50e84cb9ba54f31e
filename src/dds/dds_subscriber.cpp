#include "dds/dds_subscriber.hpp"

#include <algorithm>

#include "dds/dds_domain.hpp"
#include "dds/traffic_fields.hpp"

namespace rt {

std::set<std::string> discover_publications(const DdsConfig& config, std::chrono::milliseconds wait) {
  const dds_entity_t pp = create_participant(config.domain_id, config.security);
  const dds_entity_t reader = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  std::set<std::string> topics;
  const auto end = std::chrono::steady_clock::now() + wait;
  while (reader > 0 && std::chrono::steady_clock::now() < end) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      topics.insert(std::string(ep->topic_name) + " (" + ep->type_name + ")");
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    dds_sleepfor(DDS_MSECS(50));
  }
  delete_participant(pp);
  return topics;
}

void object_list_from_dds(const roadside_ObjectList& msg, ObjectList& out) {
  out.frame_seq = msg.frame_seq;
  out.sensor_stamp_ns = msg.sensor_stamp_ns;
  out.objects.resize(msg.objects._length);
  for (std::uint32_t i = 0; i < msg.objects._length; ++i) {
    const roadside_TrackedObject& d = msg.objects._buffer[i];
    TrackedObject& o = out.objects[i];
    o.id = d.track_id;
    std::copy(d.state, d.state + 6, o.state.begin());
    std::copy(d.covariance, d.covariance + 36, o.covariance.begin());
    o.z = d.z;
    o.dims = {d.length, d.width, d.height};
    o.dims_std = {d.length_std, d.width_std, d.height_std};
    o.existence = d.existence;
    std::copy(d.class_probs, d.class_probs + kNumClasses, o.class_smoothed.begin());
    o.class_probs = o.class_smoothed;
    o.object_class = static_cast<ObjectClass>(d.object_class);
    o.age_s = d.age;
    o.since_update_s = d.time_since_update;
    o.num_points = d.num_points;
    o.map_x = d.map_x;
    o.map_y = d.map_y;
    o.map_yaw = d.map_yaw;
    o.lat = d.latitude_deg;
    o.lon = d.longitude_deg;
    o.confirmed = d.confirmed;
  }
}

void zone_stats_from_dds(const roadside_ZoneStats& msg, ZoneStats& out) {
  out = ZoneStats{};
  const std::string kind = msg.kind;
  out.kind = kind == "line" ? StatsKind::kLine : kind == "approach" ? StatsKind::kApproach : StatsKind::kZone;
  out.name = msg.zone;
  out.interval_s = msg.interval_s;
  zone_stats_fields(out, msg, kFromIdl);
}

void event_from_dds(const roadside_TrafficEvent& msg, TrafficEvent& out) {
  out = TrafficEvent{};
  const std::string kind = msg.kind;
  for (const EventKind k : {EventKind::kPet, EventKind::kTtc, EventKind::kWrongWay, EventKind::kPedestrianOnCarriageway})
    if (kind == event_name(k)) out.kind = k;
  out.stamp_ns = msg.stamp_ns;
  out.zone_name = msg.zone;
  out.x = msg.x;
  out.y = msg.y;
  out.value = msg.value;
  snapshot_fields(out.a, msg.first, kFromIdl);
  snapshot_fields(out.b, msg.second, kFromIdl);
  out.has_b = msg.has_second;
}

dds_entity_t DdsSubscriber::make_reader(const dds_topic_descriptor_t* desc, const std::string& name, dds_qos_t* qos) {
  const dds_entity_t topic = dds_check(dds_create_topic(participant_, desc, name.c_str(), qos, nullptr), "creating topic " + name);
  const dds_entity_t r = dds_check(dds_create_reader(participant_, topic, qos, nullptr), "creating reader " + name);
  dds_delete_qos(qos);
  const dds_entity_t cond = dds_check(dds_create_readcondition(r, DDS_ANY_STATE), "creating read condition");
  dds_check(dds_waitset_attach(waitset_, cond, r), "attaching read condition");
  readers_.push_back({r, name});
  return r;
}

void DdsSubscriber::enable_traffic(const DdsConfig& config, ZoneStatsHandler on_stats, EventHandler on_event) {
  on_zone_stats_ = std::move(on_stats);
  on_event_ = std::move(on_event);
  zone_stats_reader_ = make_reader(&roadside_ZoneStats_desc, config.zone_stats_topic, zone_stats_qos());
  events_reader_ = make_reader(&roadside_TrafficEvent_desc, config.events_topic, events_qos());
}

DdsSubscriber::DdsSubscriber(const DdsConfig& config, bool best_effort, bool with_points) {
  participant_ = create_participant(config.domain_id, config.security);
  waitset_ = dds_check(dds_create_waitset(participant_), "creating waitset");
  dds_qos_t* oq = objects_qos();
  if (best_effort) dds_qset_reliability(oq, DDS_RELIABILITY_BEST_EFFORT, 0);
  objects_reader_ = make_reader(&roadside_ObjectList_desc, config.objects_topic, oq);
  diagnostics_reader_ = make_reader(&roadside_Diagnostics_desc, config.diagnostics_topic, diagnostics_qos());
  if (with_points) points_reader_ = make_reader(&roadside_PointCloudDebug_desc, config.points_topic, points_qos());
}

DdsSubscriber::~DdsSubscriber() { delete_participant(participant_); }

template <class T, class H> void DdsSubscriber::take_all(dds_entity_t reader, const H& handler) {
  constexpr int kBatch = 16;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data && handler) handler(*static_cast<const T*>(samples[i]));
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

void DdsSubscriber::poll(std::chrono::milliseconds timeout, const ObjectsHandler& on_objects,
                         const DiagnosticsHandler& on_diagnostics, const PointsHandler& on_points) {
  dds_attach_t triggered[8];
  dds_waitset_wait(waitset_, triggered, 8, DDS_MSECS(timeout.count()));
  take_all<roadside_ObjectList>(objects_reader_, on_objects);
  take_all<roadside_Diagnostics>(diagnostics_reader_, on_diagnostics);
  if (points_reader_ > 0) take_all<roadside_PointCloudDebug>(points_reader_, on_points);
  if (zone_stats_reader_ > 0) take_all<roadside_ZoneStats>(zone_stats_reader_, on_zone_stats_);
  if (events_reader_ > 0) take_all<roadside_TrafficEvent>(events_reader_, on_event_);
}

std::vector<std::string> DdsSubscriber::new_refusals() const {
  std::vector<std::string> out;
  for (const Reader& r : readers_) {
    dds_requested_incompatible_qos_status_t st{};
    if (dds_get_requested_incompatible_qos_status(r.entity, &st) < 0 || st.total_count_change <= 0 ||
        st.last_policy_id == DDS_PARTITION_QOS_POLICY_ID) {
      continue;
    }
    const bool type = st.last_policy_id == DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID;
    out.push_back("a writer of " + r.topic + " refused this reader: incompatible QoS policy " +
                  qos_policy_name(st.last_policy_id) + (type ? ", its type is not the one of idl/roadside.idl" : ""));
  }
  return out;
}

int DdsSubscriber::matched_object_writers() const {
  dds_subscription_matched_status_t st{};
  dds_get_subscription_matched_status(objects_reader_, &st);
  return static_cast<int>(st.current_count);
}

}  // namespace rt
