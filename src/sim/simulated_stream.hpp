// The embedded simulator as a packet source: a scenario ray-cast into Ouster
// packets, paced in real time, so the daemon's "simulated" source runs through
// the same decoder and frame assembly as a real sensor.
#pragma once

#include <memory>
#include <string>

#include "core/packet_stream.hpp"

namespace rt {

struct SimulatedStream {
  std::unique_ptr<PacketStream> packets;  // Ouster lidar packets (UDP payloads)
  std::string metadata_json;              // the matching Ouster sensor metadata
};

// scenario_path: a scenario YAML file; empty = the built-in intersection.
// realtime: pace packets at the sensor's rate; false = as fast as possible.
// loop: start the scenario again at its end (the embedded default loops).
// Throws std::runtime_error with a clear message on a bad scenario file.
SimulatedStream make_simulated_stream(const std::string& scenario_path, bool realtime, bool loop);

}  // namespace rt
