// A subscriber of a node's object lists and diagnostics, as a traffic centre
// runs it (roadside-echo, and the end-to-end tests).
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "core/object_list.hpp"
#include "traffic/traffic_measures.hpp"
#include "roadside.h"

namespace rt {

// The topics of every DDS writer discovered on the domain within `wait`
// (from the builtin DCPSPublication topic), as "topic (type)".
std::set<std::string> discover_publications(const DdsConfig& config, std::chrono::milliseconds wait);

// The IDL sample as the plain struct (the inverse of the publisher's conversion).
void object_list_from_dds(const roadside_ObjectList& msg, ObjectList& out);
// The traffic samples as the plain structs; names point into msg.
void zone_stats_from_dds(const roadside_ZoneStats& msg, ZoneStats& out);
void event_from_dds(const roadside_TrafficEvent& msg, TrafficEvent& out);

class DdsSubscriber {
 public:
  using ObjectsHandler = std::function<void(const roadside_ObjectList&)>;
  using DiagnosticsHandler = std::function<void(const roadside_Diagnostics&)>;
  using PointsHandler = std::function<void(const roadside_PointCloudDebug&)>;
  using ZoneStatsHandler = std::function<void(const roadside_ZoneStats&)>;
  using EventHandler = std::function<void(const roadside_TrafficEvent&)>;

  // Subscribes to the topics named in `config` (its security section applies too).
  // best_effort: ask for best-effort object lists (a lossy link that prefers fresh data).
  explicit DdsSubscriber(const DdsConfig& config, bool best_effort = false, bool with_points = false);
  ~DdsSubscriber();
  DdsSubscriber(const DdsSubscriber&) = delete;
  DdsSubscriber& operator=(const DdsSubscriber&) = delete;

  // Waits up to `timeout` for data and hands every received sample to the handlers.
  void poll(std::chrono::milliseconds timeout, const ObjectsHandler& on_objects, const DiagnosticsHandler& on_diagnostics,
            const PointsHandler& on_points = {});

  // Also subscribes to the traffic topics (docs/traffic.md); poll() hands
  // their samples to these handlers.
  void enable_traffic(const DdsConfig& config, ZoneStatsHandler on_stats, EventHandler on_event);

  // Number of matched writers of the object list topic.
  int matched_object_writers() const;

  // Writers that refused one of these readers for an incompatible QoS or type
  // (DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS) since the last call: one message
  // per topic with new refusals, naming the topic and the policy. A writer in
  // another partition is not a refusal (partitions separate on purpose).
  std::vector<std::string> new_refusals() const;

 private:
  template <class T, class H> void take_all(dds_entity_t reader, const H& handler);
  dds_entity_t make_reader(const dds_topic_descriptor_t* desc, const std::string& name, dds_qos_t* qos);

  struct Reader {
    dds_entity_t entity = 0;
    std::string topic;
  };

  dds_entity_t participant_ = 0;
  dds_entity_t objects_reader_ = 0;
  dds_entity_t diagnostics_reader_ = 0;
  dds_entity_t points_reader_ = 0;
  dds_entity_t zone_stats_reader_ = 0;
  dds_entity_t events_reader_ = 0;
  ZoneStatsHandler on_zone_stats_;
  EventHandler on_event_;
  std::vector<Reader> readers_;
  dds_entity_t waitset_ = 0;
};

}  // namespace rt
