// The embedded simulator as a PacketStream: renders a frame when the previous
// one's packets are used up, and in real time releases each packet at the
// sensor time of its last column (sensor time = CLOCK_REALTIME at the start
// plus scenario time, so latency measured from the sensor stamp is real).
#include "sim/simulated_stream.hpp"

#include <algorithm>
#include <ctime>
#include <stdexcept>
#include <thread>

#include "sim/ouster_packets.hpp"
#include "sim/simulator.hpp"

namespace rt {
namespace {

std::int64_t realtime_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

class SimulatedPacketStream final : public PacketStream {
 public:
  SimulatedPacketStream(sim::Scenario sc, bool realtime, bool loop) : sim_(std::move(sc)), realtime_(realtime), loop_(loop) {
    port_ = static_cast<std::uint16_t>(sim_.sensor().udp_port_lidar);
  }

  PacketStatus next(Packet& packet, std::chrono::milliseconds timeout) override {
    if (!started_) {
      // Sensor time starts with the first read, not at construction: the
      // daemon sets up DDS between the two, and the first frame must not
      // start late.
      sim_.set_start_epoch_ns(realtime_ns());
      started_ = true;
    }
    if (next_packet_ >= batch_.count()) {
      if (!loop_ && frame_ >= sim_.frames_per_run()) return PacketStatus::kEnd;
      sim_.render(frame_++, render_);
      sim::encode_frame_packets(sim_.sensor(), render_, batch_);
      next_packet_ = 0;
    }
    if (realtime_) {
      const std::int64_t due = batch_.release_ns[next_packet_];
      const std::int64_t now = realtime_ns();
      if (due > now) {
        const std::int64_t wait = due - now;
        const std::int64_t limit = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
        if (wait > limit) {
          std::this_thread::sleep_for(std::chrono::nanoseconds(limit));
          return PacketStatus::kTimeout;
        }
        std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
      }
    }
    packet.data = batch_.packet(next_packet_);
    packet.size = batch_.packet_size;
    packet.host_time_ns = realtime_ns();
    packet.dst_port = port_;
    ++next_packet_;
    return PacketStatus::kPacket;
  }

 private:
  sim::Simulator sim_;
  bool realtime_;
  bool loop_;
  bool started_ = false;
  std::uint16_t port_ = 7502;
  std::int64_t frame_ = 0;
  sim::FrameRender render_;
  sim::PacketBatch batch_;
  std::size_t next_packet_ = 0;
};

}  // namespace

SimulatedStream make_simulated_stream(const std::string& scenario_path, bool realtime, bool loop) {
  sim::Scenario sc = scenario_path.empty() ? sim::default_scenario() : sim::load_scenario(scenario_path);
  if (sim::is_spinning_preset(sc.sensor.preset)) {
    throw std::runtime_error("source type simulated streams the Ouster and e1r presets; sensor preset '" + sc.sensor.preset +
                             "': write its capture with roadside-sim and replay it (source type pcap)");
  }
  const std::string meta = sim::metadata_json(sim::make_sensor_model(sc.sensor));
  SimulatedStream s;
  s.packets = std::make_unique<SimulatedPacketStream>(std::move(sc), realtime, loop);
  s.metadata_json = meta;
  return s;
}

}  // namespace rt
