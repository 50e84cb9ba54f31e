// The node's DDS writers: object lists, diagnostics and (debug only) points.
// Conversion from the plain structs to the IDL types happens here, once.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "core/diagnostics.hpp"
#include "core/object_list.hpp"
#include "core/point_cloud.hpp"
#include "traffic/traffic_measures.hpp"

struct roadside_TrackedObject;
struct roadside_ObjectList;

namespace rt {

class SerdataPool;

class DdsPublisher {
 public:
  // max_objects: the object-list buffer is sized once; longer lists are cut and counted.
  // log_period_s: a refused reader (below) is logged at most once per period and topic.
  DdsPublisher(const DdsConfig& config, const std::string& node_id, std::size_t max_objects, double log_period_s = 5.0,
               bool traffic = false);
  ~DdsPublisher();
  DdsPublisher(const DdsPublisher&) = delete;
  DdsPublisher& operator=(const DdsPublisher&) = delete;

  // Writes one object list. publish_ns is stamped into the sample; latency_ms
  // is the frame's last packet -> this write. Returns false if the write failed.
  bool publish_objects(const ObjectList& list, std::int64_t publish_ns, double latency_ms) noexcept;
  bool publish_diagnostics(const DiagnosticsSnapshot& d) noexcept;
  // Only when config.publish_points; a no-op (false) otherwise.
  bool publish_points(const PointCloud& base_points, std::uint64_t frame_seq, std::int64_t stamp_ns) noexcept;
  // Traffic measures (docs/traffic.md); the writers exist only with `traffic`
  // on (a no-op, false, otherwise). frame: "base" or "map".
  bool publish_zone_stats(const ZoneStats& s, const char* frame) noexcept;
  bool publish_event(const TrafficEvent& e, const char* frame) noexcept;

  std::uint64_t objects_truncated() const noexcept { return objects_truncated_; }
  std::uint64_t write_errors() const noexcept { return write_errors_; }

  // Readers refused by a writer of the node for an incompatible QoS or type
  // (DDS_OFFERED_INCOMPATIBLE_QOS_STATUS), since start: distinct readers, by
  // their GUID. Cyclone reports a refused reader at each check of the match;
  // each such reader counts once. They are the readers of the writer's topic
  // (DCPSSubscription) in its partition that the writer did not match. Each
  // report is logged as a warning naming the topic and the policy, at most
  // once per log period and topic (the refusals not logged go with the next
  // line), and the diagnostics carry the count (reader_refusals). A reader in
  // another partition is not refused (partitions separate on purpose): not
  // counted. At most kMaxRefusedReaders are told apart.
  std::uint64_t reader_refusals() const noexcept;
  static constexpr std::size_t kMaxRefusedReaders = 1024;
  // Cyclone's reports of refusals behind that count (one reader, one or more reports).
  std::uint64_t reader_refusal_reports() const noexcept;
  void set_log_period(double seconds) noexcept;

  // Object lists are written from a pool of reused serdatas (serdata_pool.hpp):
  // no heap allocation per write once warm. Writes that took plain dds_write
  // instead (the pool is off, or Cyclone still held all of its serdatas):
  std::uint64_t objects_fallback_writes() const noexcept;
  std::uint64_t objects_pooled_writes() const noexcept;
  std::size_t objects_pool_slots() const noexcept;
  // Empty while the pool is on; otherwise why it is off.
  std::string objects_pool_off_reason() const;
  // Serdatas made at start and at most (each holds a serialised list of max_objects).
  static constexpr std::size_t kObjectsPoolInitial = 2;
  static constexpr std::size_t kObjectsPoolMax = 8;

 private:
  struct RefusalLog;
  static void on_reader_refused(dds_entity_t writer, dds_offered_incompatible_qos_status_t status, void* arg);
  void note_refused_readers(RefusalLog& log) const noexcept;
  static constexpr std::size_t kMaxMatchedReaders = 256;
  static constexpr std::size_t kMaxKnownReaders = 512;  // DCPSSubscription samples looked at

  dds_entity_t participant_ = 0;
  // One per writer, the listener's argument; outlives the writers (deleted with the participant).
  std::vector<std::unique_ptr<RefusalLog>> refusal_logs_;
  dds_entity_t subscriptions_reader_ = 0;  // DCPSSubscription: the readers this participant knows
  mutable std::mutex readers_mutex_;
  mutable std::vector<dds_guid_t> refused_readers_;  // reserved at kMaxRefusedReaders
  mutable std::vector<void*> subscription_samples_;  // kMaxKnownReaders, lent by Cyclone
  mutable std::vector<dds_sample_info_t> subscription_infos_;
  std::atomic<std::int64_t> log_period_ns_;
  dds_entity_t objects_writer_ = 0;
  dds_entity_t diagnostics_writer_ = 0;
  dds_entity_t points_writer_ = 0;
  dds_entity_t zone_stats_writer_ = 0;
  dds_entity_t events_writer_ = 0;
  std::uint64_t event_seq_ = 0;
  dds_instance_handle_t objects_instance_ = 0;  // registered once (see the constructor)
  dds_instance_handle_t diagnostics_instance_ = 0;
  dds_instance_handle_t points_instance_ = 0;
  std::string node_id_;
  std::vector<roadside_TrackedObject> objects_buf_;
  // The longest list (max_objects, in objects_buf_) with the node's key: the pool sizes its serdatas by it.
  std::unique_ptr<roadside_ObjectList> objects_prototype_;
  std::unique_ptr<SerdataPool> objects_pool_;
  std::vector<float> points_buf_;
  std::uint64_t objects_truncated_ = 0;
  std::uint64_t write_errors_ = 0;
};

}  // namespace rt
