// roadside-udp-replay: feeds the daemon's UDP receive path at the sensor's rate.
//
//   roadside-udp-replay --scenario S2 --metadata-out s2.json --port 17502 --duration 120
//       renders a roadside-bench scenario live (one sensor) and sends each
//       Ouster packet at the sensor time of its last column (sensor time =
//       CLOCK_REALTIME at start + scenario time, so the daemon's latency
//       measured from the sensor stamp is real);
//   roadside-udp-replay --pcap capture.pcap --port 17502
//       replays the UDP payloads of a capture (roadside-sim writes them) at
//       their recorded spacing.
// Packets go to 127.0.0.1.
#include <CLI/CLI.hpp>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <pcap/pcap.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "bench_scenarios.hpp"
#include "sim/ouster_packets.hpp"
#include "sim/sensor_model.hpp"
#include "sim/simulator.hpp"

namespace {

std::int64_t realtime_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t due) {
  const std::int64_t now = realtime_ns();
  if (due > now) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
}

class Sender {
 public:
  explicit Sender(int port) : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    if (fd_ < 0) throw std::runtime_error("socket() failed");
    addr_.sin_family = AF_INET;
    addr_.sin_port = htons(static_cast<std::uint16_t>(port));
    addr_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  ~Sender() { close(fd_); }
  Sender(const Sender&) = delete;
  Sender& operator=(const Sender&) = delete;
  void send(const std::uint8_t* data, std::size_t size) {
    if (sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&addr_), sizeof(addr_)) < 0) ++errors;
    ++sent;
  }
  std::uint64_t sent = 0, errors = 0;

 private:
  int fd_;
  sockaddr_in addr_{};
};

int replay_pcap(const std::string& path, Sender& out, double duration_s) {
  char err[PCAP_ERRBUF_SIZE];
  pcap_t* p = pcap_open_offline(path.c_str(), err);
  if (p == nullptr) {
    std::fprintf(stderr, "roadside-udp-replay: %s: %s\n", path.c_str(), err);
    return 1;
  }
  pcap_pkthdr* h = nullptr;
  const u_char* d = nullptr;
  std::int64_t first_rec = -1, start = 0;
  while (pcap_next_ex(p, &h, &d) == 1) {
    // Ethernet (14 B) / IPv4 (IHL) / UDP (8 B), as roadside-sim writes them.
    if (h->caplen < 42 || d[12] != 0x08 || d[13] != 0x00 || d[23] != 17) continue;
    const std::size_t ihl = static_cast<std::size_t>(d[14] & 0x0F) * 4;
    const std::size_t off = 14 + ihl + 8;
    if (h->caplen <= off) continue;
    const std::int64_t rec =
        static_cast<std::int64_t>(h->ts.tv_sec) * 1000000000LL + static_cast<std::int64_t>(h->ts.tv_usec) * 1000LL;
    if (first_rec < 0) {
      first_rec = rec;
      start = realtime_ns();
    }
    if (duration_s > 0 && static_cast<double>(rec - first_rec) * 1e-9 > duration_s) break;
    sleep_until_ns(start + (rec - first_rec));
    out.send(d + off, h->caplen - off);
  }
  pcap_close(p);
  return 0;
}

int replay_scenario(const std::string& name, const std::string& metadata_out, Sender& out, double duration_s) {
  const auto defs = rt::bench::standard_scenarios();
  const rt::bench::ScenarioDef* def = nullptr;
  for (const auto& d : defs) {
    if (d.name == name) def = &d;
  }
  if (def == nullptr) {
    std::fprintf(stderr, "roadside-udp-replay: unknown scenario %s\n", name.c_str());
    return 2;
  }
  rt::sim::Simulator sim(rt::bench::make_scenario(*def, 0));
  if (!metadata_out.empty()) std::ofstream(metadata_out) << rt::sim::metadata_json(sim.sensor());
  const std::int64_t start = realtime_ns();
  sim.set_start_epoch_ns(start);
  rt::sim::FrameRender render;
  rt::sim::PacketBatch batch;
  const std::int64_t frames = static_cast<std::int64_t>(duration_s * sim.sensor().frame_rate_hz);
  for (std::int64_t k = 0; k < frames; ++k) {
    sim.render(k, render);
    rt::sim::encode_frame_packets(sim.sensor(), render, batch);
    for (std::size_t i = 0; i < batch.count(); ++i) {
      sleep_until_ns(batch.release_ns[i]);
      out.send(batch.packet(i), batch.packet_size);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roadside-udp-replay: Ouster packets to 127.0.0.1 at the sensor's rate"};
  std::string scenario, pcap_path, metadata_out;
  int port = 7502;
  double duration = 120.0;
  app.add_option("--scenario", scenario, "roadside-bench scenario rendered live (S0..S2, S6: one sensor)");
  app.add_option("--pcap", pcap_path, "capture to replay instead");
  app.add_option("--metadata-out", metadata_out, "write the scenario's Ouster metadata JSON here");
  app.add_option("--port", port, "UDP destination port");
  app.add_option("--duration", duration, "seconds to send (pcap: 0 = whole capture)");
  CLI11_PARSE(app, argc, argv);
  if (scenario.empty() == pcap_path.empty()) {
    std::fprintf(stderr, "roadside-udp-replay: give exactly one of --scenario, --pcap\n");
    return 2;
  }
  Sender out(port);
  const int rc = pcap_path.empty() ? replay_scenario(scenario, metadata_out, out, duration) : replay_pcap(pcap_path, out, duration);
  std::fprintf(stderr, "roadside-udp-replay: %llu packets sent, %llu send errors\n", static_cast<unsigned long long>(out.sent),
               static_cast<unsigned long long>(out.errors));
  return rc;
}
