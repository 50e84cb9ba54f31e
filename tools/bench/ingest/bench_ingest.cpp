// Ingest figures: decode + frame assembly in ns per point for each family,
// and the CPU share of one core for live UDP receive at a real sensor's rate
// (a sender process replays a capture on loopback at its original pacing).
//
//   bench-ingest [DATA_DIR] [--udp-seconds N]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ingest/clock.hpp"
#include "ingest/decoder_factory.hpp"
#include "ingest/decoding_frame_source.hpp"
#include "ingest/ouster_metadata.hpp"
#include "ingest/pcap_stream.hpp"
#include "ingest/udp_stream.hpp"

namespace fs = std::filesystem;
using namespace rt;

namespace {

struct Case {
  const char* name;
  SourceConfig cfg;
};

SourceConfig pcap_cfg(SensorFamily fam, const fs::path& pcap, const fs::path& meta, int port) {
  SourceConfig c;
  c.type = SourceType::kPcap;
  c.family = fam;
  c.pcap = pcap.string();
  c.metadata = meta.string();
  c.port = port;
  c.replay_speed = 0;
  return c;
}

std::vector<std::vector<std::uint8_t>> load_packets(const SourceConfig& c) {
  PcapPacketStream s(PcapReplayOptions{.path = c.pcap, .port = c.port, .speed = 0});
  std::vector<std::vector<std::uint8_t>> out;
  Packet p;
  while (s.next(p, std::chrono::milliseconds(0)) == PacketStatus::kPacket) out.emplace_back(p.data, p.data + p.size);
  return out;
}

std::int64_t thread_cpu_ns() { return clock_ns(CLOCK_THREAD_CPUTIME_ID); }

// A capture of one Ouster frame replayed again repeats its frame id, which
// assembly rightly ignores as a duplicate: give each pass its own frame id.
void bump_ouster_frame_id(std::uint8_t* p, std::size_t size, bool legacy, int columns_per_packet, int delta) {
  auto add = [&](std::size_t off) {
    std::uint16_t v;
    std::memcpy(&v, p + off, 2);
    v = static_cast<std::uint16_t>(v + delta);
    std::memcpy(p + off, &v, 2);
  };
  if (!legacy) {
    add(2);
    return;
  }
  const std::size_t col = size / static_cast<std::size_t>(columns_per_packet);
  for (int c = 0; c < columns_per_packet; ++c) add(static_cast<std::size_t>(c) * col + 10);
}

struct OusterPatch {
  bool active = false, legacy = false;
  int cpp = 16;
};
OusterPatch ouster_patch(const SourceConfig& c) {
  OusterPatch o;
  if (c.family != SensorFamily::kOuster) return o;
  const auto m = load_ouster_metadata(c.metadata);
  o.active = true;
  o.legacy = m.profile == OusterProfile::kLegacy;
  o.cpp = m.columns_per_packet;
  return o;
}

void bench_decode(const Case& c) {
  auto packets = load_packets(c.cfg);
  const OusterPatch patch = ouster_patch(c.cfg);
  auto dec = make_decoder(c.cfg);
  Frame f;
  f.points.reserve(dec->max_points_per_frame());
  std::size_t points = 0, frames = 0;
  // Warm up once (first frames reserve their buffers), then time enough passes for ~0.5 s.
  for (const auto& p : packets) {
    (void)dec->feed(p.data(), p.size(), 0);
    while (dec->pop_frame(f)) {}
  }
  const auto t0 = steady_ns();
  int passes = 0;
  while (steady_ns() - t0 < 500000000LL || passes < 3) {
    for (auto& p : packets) {
      if (patch.active) bump_ouster_frame_id(p.data(), p.size(), patch.legacy, patch.cpp, 1);
      (void)dec->feed(p.data(), p.size(), 0);
      while (dec->pop_frame(f)) {
        points += f.points.size();
        ++frames;
      }
    }
    ++passes;
  }
  const double ns = static_cast<double>(steady_ns() - t0);
  std::printf("  %-34s %8.2f ns/point  (%zu frames, %.0f points/frame, %.1f Mpoints/s)\n", c.name,
              ns / static_cast<double>(points), frames, static_cast<double>(points) / static_cast<double>(frames),
              static_cast<double>(points) / ns * 1e3);
}

// Sender process: replays the capture's payloads to 127.0.0.1:port at the original pacing, in a loop.
[[noreturn]] void sender(const SourceConfig& cfg, int src_port, int dst_port, double seconds) {
  const std::size_t per_pass = load_packets(cfg).size();
  const OusterPatch patch = ouster_patch(cfg);
  PcapPacketStream s(PcapReplayOptions{.path = cfg.pcap, .port = src_port, .speed = 1.0, .loop = true});
  std::vector<std::uint8_t> buf;
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(dst_port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  Packet p;
  std::uint64_t sent = 0;
  const auto end = steady_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (steady_ns() < end) {
    if (s.next(p, std::chrono::milliseconds(50)) != PacketStatus::kPacket) continue;
    buf.assign(p.data, p.data + p.size);
    if (patch.active) bump_ouster_frame_id(buf.data(), buf.size(), patch.legacy, patch.cpp, static_cast<int>(sent / per_pass));
    if (::sendto(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) == static_cast<ssize_t>(p.size)) ++sent;
  }
  std::printf("    sender: %llu packets in %.1f s (%.0f packets/s)\n", static_cast<unsigned long long>(sent), seconds,
              static_cast<double>(sent) / seconds);
  std::fflush(stdout);
  _exit(0);
}

void bench_udp(const Case& c, int src_port, double seconds) {
  UdpOptions uo;
  uo.bind_address = "127.0.0.1";
  uo.port = 0;
  auto stream = std::make_unique<UdpPacketStream>(uo);
  const int port = stream->port();
  auto* raw = stream.get();
  DecodingSourceOptions so;
  so.stream_drops = [raw] { return raw->kernel_drops(); };
  DecodingFrameSource src(std::move(stream), make_decoder(c.cfg), so);
  std::printf("  %s: %s\n", c.name, src.describe().c_str());
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid == 0) sender(c.cfg, src_port, port, seconds);
  Frame f;
  const auto w0 = steady_ns();
  const auto c0 = thread_cpu_ns();
  const auto end = w0 + static_cast<std::int64_t>((seconds + 0.3) * 1e9);
  std::size_t frames = 0;
  while (steady_ns() < end) {
    if (src.next(f, std::chrono::milliseconds(100)) == SourceStatus::kFrame) ++frames;
  }
  const double cpu = static_cast<double>(thread_cpu_ns() - c0), wall = static_cast<double>(steady_ns() - w0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const auto& k = src.counters();
  std::printf("    receiver: %llu packets, %zu frames (%llu incomplete), dropped %llu (kernel %llu), refused %llu\n",
              static_cast<unsigned long long>(k.packets_received.load()), frames,
              static_cast<unsigned long long>(k.frames_incomplete.load()),
              static_cast<unsigned long long>(k.packets_dropped.load()), static_cast<unsigned long long>(raw->kernel_drops()),
              static_cast<unsigned long long>(k.refused_total()));
  std::printf("    CPU of the receive + decode + assembly thread: %.2f %% of one core (%.3f s CPU in %.2f s)\n",
              100.0 * cpu / wall, cpu * 1e-9, wall * 1e-9);
}

// Receive only (no decode): the socket path's own CPU share.
void bench_receive_only(const Case& c, int src_port, double seconds) {
  UdpOptions uo;
  uo.bind_address = "127.0.0.1";
  uo.port = 0;
  UdpPacketStream s(uo);
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid == 0) sender(c.cfg, src_port, s.port(), seconds);
  Packet p;
  std::uint64_t n = 0, bytes = 0;
  const auto w0 = steady_ns();
  const auto c0 = thread_cpu_ns();
  const auto end = w0 + static_cast<std::int64_t>((seconds + 0.3) * 1e9);
  while (steady_ns() < end) {
    if (s.next(p, std::chrono::milliseconds(100)) == PacketStatus::kPacket) {
      ++n;
      bytes += p.size;
    }
  }
  const double cpu = static_cast<double>(thread_cpu_ns() - c0), wall = static_cast<double>(steady_ns() - w0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::printf("    receive only: %llu packets (%.1f MB/s), kernel drops %llu, CPU %.2f %% of one core\n",
              static_cast<unsigned long long>(n), static_cast<double>(bytes) / wall * 1e3,
              static_cast<unsigned long long>(s.kernel_drops()), 100.0 * cpu / wall);
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = fs::path(RT_SOURCE_DIR) / ".." / "shared" / "data";
  double udp_seconds = 10.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--udp-seconds") == 0 && i + 1 < argc) udp_seconds = std::atof(argv[++i]);
    else data = argv[i];
  }
  if (!fs::exists(data)) {
    std::fprintf(stderr, "bench-ingest: no shared data at %s\n", data.string().c_str());
    return 1;
  }
  const fs::path o = data / "ouster-sdk", n = data / "nebula";
  std::vector<Case> cases = {
      {"Ouster OS-2-128 RNG19 (1 frame)", pcap_cfg(SensorFamily::kOuster, o / "OS-2-128-U1_v2.3.0_1024x10.pcap", o / "OS-2-128-U1_v2.3.0_1024x10.json", 7502)},
      {"Ouster OS-1-128 RNG15 (3 frames)", pcap_cfg(SensorFamily::kOuster, o / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap", o / "OS-1-128_v2.3.0_1024x10.json", 7502)},
      {"Ouster OS-1-32 LEGACY", pcap_cfg(SensorFamily::kOuster, o / "OS-1-32-G_v2.1.1_1024x10.pcap", o / "OS-1-32-G_v2.1.1_1024x10.json", 7502)},
      {"Velodyne VLS-128", pcap_cfg(SensorFamily::kVelodyne, n / "velodyne_vls128/DERIVED_velodyne_vls128_from_bag.pcap", n / "velodyne_vls128/VLS128.yaml", 2368)},
      {"Velodyne VLP-16 dual", pcap_cfg(SensorFamily::kVelodyne, n / "velodyne_vlp16/DERIVED_velodyne_vlp16_from_bag.pcap", n / "velodyne_vlp16/VLP16.yaml", 2368)},
      {"Hesai Pandar64 dual", pcap_cfg(SensorFamily::kHesai, n / "hesai_pandar64/DERIVED_hesai_pandar64_from_bag.pcap", n / "hesai_pandar64/Pandar64.csv", 2368)},
      {"Hesai PandarXT32 dual", pcap_cfg(SensorFamily::kHesai, n / "hesai_pandarxt32/DERIVED_hesai_pandarxt32_from_bag.pcap", n / "hesai_pandarxt32/PandarXT32.csv", 2368)},
  };
  cases[3].cfg.velodyne_model = "VLS128";
  cases[4].cfg.velodyne_model = "VLP16";
  cases[5].cfg.hesai_model = "Pandar64";
  cases[6].cfg.hesai_model = "PandarXT32";
  std::printf("decode + frame assembly (packets in memory, one thread):\n");
  for (const auto& c : cases) {
    if (fs::exists(c.cfg.pcap)) bench_decode(c);
  }
  std::printf("live UDP on loopback at the capture's original rate, %.0f s each:\n", udp_seconds);
  if (fs::exists(cases[0].cfg.pcap)) {
    bench_udp(cases[0], 7502, udp_seconds);
    bench_receive_only(cases[0], 7502, udp_seconds);
  }
  if (fs::exists(cases[3].cfg.pcap)) {
    bench_udp(cases[3], 2368, udp_seconds);
    bench_receive_only(cases[3], 2368, udp_seconds);
  }
  return 0;
}
