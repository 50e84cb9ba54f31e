// Configuration of the sensor source (live UDP, capture replay, PCD folder, simulator).
#pragma once

#include <string>

#include "core/config_fields.hpp"

namespace rt {

enum class SourceType { kSimulated, kUdp, kPcap, kPcd };
enum class SensorFamily { kOuster, kVelodyne, kHesai };
enum class IncompleteFrames { kPublish, kDrop };

struct SourceConfig {
  SourceType type = SourceType::kSimulated;
  SensorFamily family = SensorFamily::kOuster;
  std::string metadata;                  // Ouster metadata JSON / Velodyne calibration YAML / Hesai angle-correction CSV
  std::string pcap;                      // capture file, pcap or pcapng (type pcap)
  std::string scenario;                  // simulator scenario YAML (type simulated); empty = built-in
  double replay_speed = 1.0;             // 1 = original pacing, 0 = as fast as possible (pcap, simulated)
  bool loop = false;                     // replay again at the end (pcap, pcd); a finite replay ends the daemon
  std::string bind_address = "0.0.0.0";  // local IPv4 address (udp); the interface for multicast
  int port = 7502;                       // UDP port of the lidar packets (udp); pcap: keep only this destination port, 0 = all
  std::string multicast_group;           // IPv4 multicast group to join (udp); empty = unicast / broadcast
  int receive_buffer_bytes = 8 * 1024 * 1024;  // [bytes] socket receive buffer request (udp); 0 = system default
  int receive_batch = 32;                      // [datagrams] per recvmmsg call (udp)
  int receive_coalesce_us = 5000;              // [us] wait after a partial batch so the next recvmmsg takes many (udp); 0 = none
  bool receive_hold = true;   // (udp) wait longer while the frame cannot be complete yet (UdpPacketStream::set_hold)
  std::string pcd_folder;     // folder of .pcd files (type pcd)
  double pcd_rate_hz = 10.0;  // [Hz] PCD frames per second; 0 = as fast as possible
  IncompleteFrames incomplete_frames = IncompleteFrames::kPublish;  // publish marked, or drop; counted either way
  double min_complete = 0.999;                                      // [fraction 0..1] below this a frame counts as incomplete
  bool ouster_second_return = true;                                 // Ouster DUAL profile: emit second returns as points
  std::string velodyne_model = "VLP16";                             // VLP16, VLP32C, HDL32E, VLS128
  std::string hesai_model = "Pandar40P";  // Pandar40P, Pandar64, PandarQT64, PandarQT128, PandarXT16, PandarXT32, PandarXT32M
  double cut_azimuth_deg = 0.0;           // [deg] Velodyne/Hesai: azimuth where one frame ends and the next begins
  double min_range_m = 0.0;               // [m] Velodyne/Hesai: drop returns nearer than this (0 = keep all non-zero)
  double max_range_m = 1000.0;            // [m] Velodyne/Hesai: drop returns farther than this
  double fov_min_deg = 0.0;               // [deg] Velodyne/Hesai: keep azimuths in [fov_min, fov_max] (wraps when min > max)
  double fov_max_deg = 360.0;             // [deg]
  bool velodyne_ros_azimuth = false;      // Velodyne: firing azimuths as the ROS driver / nebula compute them

  template <class V> void visit(V& v) {
    v.choice(
        "type", type,
        {{"simulated", SourceType::kSimulated}, {"udp", SourceType::kUdp}, {"pcap", SourceType::kPcap}, {"pcd", SourceType::kPcd}},
        {.doc = "where frames come from"});
    v.choice("family", family,
             {{"ouster", SensorFamily::kOuster}, {"velodyne", SensorFamily::kVelodyne}, {"hesai", SensorFamily::kHesai}},
             {.doc = "sensor family of the packets"});
    v.field("metadata", metadata,
            {.doc = "sensor metadata or calibration file: Ouster JSON, Velodyne calibration YAML, Hesai angle-correction CSV"});
    v.field("scenario", scenario, {.doc = "simulator scenario file; empty = the built-in intersection"});
    v.field("pcap", pcap, {.doc = "capture file to replay, pcap or pcapng (type pcap)"});
    v.field("replay_speed", replay_speed,
            {.min = 0.0, .max = 1000.0, .doc = "replay pacing factor; 1 = as recorded, 0 = as fast as possible"});
    v.field("loop", loop, {.doc = "replay in a loop; otherwise the daemon ends after the last frame"});
    v.field("bind_address", bind_address, {.doc = "local IPv4 address for live UDP (the interface for multicast)"});
    v.field("port", port,
            {.min = 0, .max = 65535, .doc = "UDP port of the lidar packets; for pcap the destination-port filter, 0 = all"});
    v.field("multicast_group", multicast_group, {.doc = "IPv4 multicast group to join (udp); empty = none"});
    v.field("receive_buffer_bytes", receive_buffer_bytes,
            {.unit = "bytes", .min = 0.0, .max = 1073741824.0, .doc = "socket receive buffer (udp); 0 = system default"});
    v.field("receive_batch", receive_batch, {.min = 1.0, .max = 1024.0, .doc = "datagrams per recvmmsg call (udp)"});
    v.field(
        "receive_coalesce_us", receive_coalesce_us,
        {.unit = "us",
         .min = 0.0,
         .max = 20000.0,
         .doc = "wait after a partial batch so one recvmmsg takes many datagrams (udp); adds at most this latency; 0 = none"});
    v.field(
        "receive_hold", receive_hold,
        {.doc =
             "udp: in the middle of a frame, wait until its last packets can be due (from the revolution still to come) instead "
             "of receive_coalesce_us, so a frame costs a few wake-ups; the frame's last packet is still received within "
             "receive_coalesce_us (a frame cut short by a sensor restart can wait up to the hold); bounded by half the socket "
             "buffer at the measured rate; the packet counters then advance about once a frame; off with receive_coalesce_us 0"});
    v.field("pcd_folder", pcd_folder, {.doc = "folder of .pcd files played as frames in name order (type pcd)"});
    v.field("pcd_rate_hz", pcd_rate_hz,
            {.unit = "Hz", .min = 0.0, .max = 1000.0, .doc = "PCD frames per second; 0 = as fast as possible"});
    v.choice("incomplete_frames", incomplete_frames, {{"publish", IncompleteFrames::kPublish}, {"drop", IncompleteFrames::kDrop}},
             {.doc = "frames with missing packets: publish with completeness marked, or drop (counted either way)"});
    v.field("min_complete", min_complete, {.min = 0.0, .max = 1.0, .doc = "completeness below which a frame counts as incomplete"});
    v.field("ouster_second_return", ouster_second_return, {.doc = "Ouster dual-return profile: emit second returns as points"});
    v.field("velodyne_model", velodyne_model, {.doc = "Velodyne model: VLP16, VLP32C, HDL32E, VLS128"});
    v.field("hesai_model", hesai_model,
            {.doc = "Hesai model: Pandar40P, Pandar64, PandarQT64, PandarQT128, PandarXT16, PandarXT32, PandarXT32M"});
    v.field("cut_azimuth_deg", cut_azimuth_deg,
            {.unit = "deg", .min = 0.0, .max = 360.0, .doc = "Velodyne/Hesai: azimuth where a frame ends"});
    v.field("min_range_m", min_range_m, {.unit = "m", .min = 0.0, .max = 1000.0, .doc = "Velodyne/Hesai: drop nearer returns"});
    v.field("max_range_m", max_range_m, {.unit = "m", .min = 0.0, .max = 10000.0, .doc = "Velodyne/Hesai: drop farther returns"});
    v.field("fov_min_deg", fov_min_deg, {.unit = "deg", .min = 0.0, .max = 360.0, .doc = "Velodyne/Hesai: first azimuth kept"});
    v.field("velodyne_ros_azimuth", velodyne_ros_azimuth,
            {.doc = "Velodyne: firing azimuths as the ROS driver and nebula compute them (VLP-16, VLS-128: no interpolation "
                    "inside dual-return pairs and VLS-128 bank groups; VLP-32C, HDL-32E: every laser at its block's azimuth) "
                    "instead of by the manual's firing times"});
    v.field("fov_max_deg", fov_max_deg,
            {.unit = "deg", .min = 0.0, .max = 360.0, .doc = "Velodyne/Hesai: last azimuth kept (wraps when below fov_min_deg)"});
  }
};

}  // namespace rt
