// Configuration of the sensor source (live UDP, capture replay, PCD folder, simulator).
#pragma once

#include <string>

#include "core/config_fields.hpp"

namespace rt {

enum class SourceType { kSimulated, kUdp, kPcap, kPcd };
enum class SensorFamily { kOuster, kVelodyne, kHesai };

struct SourceConfig {
  SourceType type = SourceType::kSimulated;
  SensorFamily family = SensorFamily::kOuster;
  std::string metadata;            // sensor metadata / calibration file
  std::string pcap;                // capture file (type pcap)
  std::string scenario;            // simulator scenario YAML (type simulated); empty = built-in
  double replay_speed = 1.0;       // 1 = original pacing, 0 = as fast as possible
  bool loop = false;
  std::string bind_address = "0.0.0.0";
  int port = 7502;

  template <class V> void visit(V& v) {
    v.choice("type", type, {{"simulated", SourceType::kSimulated}, {"udp", SourceType::kUdp}, {"pcap", SourceType::kPcap}, {"pcd", SourceType::kPcd}}, {.doc = "where frames come from"});
    v.choice("family", family, {{"ouster", SensorFamily::kOuster}, {"velodyne", SensorFamily::kVelodyne}, {"hesai", SensorFamily::kHesai}}, {.doc = "sensor family of the packets"});
    v.field("metadata", metadata, {.doc = "sensor metadata or calibration file"});
    v.field("scenario", scenario, {.doc = "simulator scenario file; empty = the built-in intersection"});
    v.field("pcap", pcap, {.doc = "capture file to replay (type pcap)"});
    v.field("replay_speed", replay_speed, {.min = 0.0, .max = 1000.0, .doc = "replay pacing factor; 0 = as fast as possible"});
    v.field("loop", loop, {.doc = "replay in a loop"});
    v.field("bind_address", bind_address, {.doc = "local address for live UDP"});
    v.field("port", port, {.min = 1, .max = 65535, .doc = "UDP port of the lidar packets"});
  }
};

}  // namespace rt
