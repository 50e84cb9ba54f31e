// Ingest figures: decode + frame assembly in ns per point for each family,
// and the CPU share of one core for live UDP receive at a real sensor's rate
// (a sender process replays a capture on loopback at its original pacing).
//
//   bench-ingest [DATA_DIR] [--udp-seconds N] [--runs N] [--coalesce-us N]
//                [--only SUBSTRING] [--no-decode] [--no-live] [--decode-passes N]
//                [--no-hold] [--timeout-ms N] [--batch N]
//
// The live CPU share is the receiving thread's own (user + system time of
// this thread; the sender is another process), per case the median of --runs
// runs (default 3), with the datagrams sent and received. On loopback the
// kernel's receive path (IP/UDP, queueing on the socket) runs in the sender's
// send call; with a real NIC it runs in the interrupt / softirq context of
// whichever CPU takes the interrupt, not in this thread either.
// --decode-passes N: exactly N passes over the capture (the first one
// included) instead of ~0.5 s, for instruction counts under callgrind.
// The receiving loop calls FrameSource::next with the daemon's ingest timeout
// (--timeout-ms, default 100) on a source built as the daemon builds it
// (make_udp_frame_source), with the hold (source.receive_hold) unless --no-hold.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_ZERO_STATS
#define CALLGRIND_DUMP_STATS
#endif

#include "ingest/clock.hpp"
#include "ingest/decoder_factory.hpp"
#include "ingest/decoding_frame_source.hpp"
#include "ingest/frame_source_factory.hpp"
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

void bench_decode(const Case& c, int fixed_passes) {
  auto packets = load_packets(c.cfg);
  const OusterPatch patch = ouster_patch(c.cfg);
  auto dec = make_decoder(c.cfg);
  Frame f;
  f.points.reserve(dec->max_points_per_frame());
  std::size_t points = 0, frames = 0;
  // Warm up (the first frames size their buffers), then time enough passes
  // for ~0.5 s, or exactly --decode-passes (counted alone under callgrind).
  for (int w = 0; w < (fixed_passes > 0 ? 3 : 1); ++w) {
    for (auto& p : packets) {
      if (patch.active && w > 0) bump_ouster_frame_id(p.data(), p.size(), patch.legacy, patch.cpp, 1);
      (void)dec->feed(p.data(), p.size(), 0);
      while (dec->pop_frame(f)) {
      }
    }
  }
  if (fixed_passes > 0) CALLGRIND_ZERO_STATS;
  const auto t0 = steady_ns();
  int passes = 0;
  while (fixed_passes > 0 ? passes < fixed_passes : (steady_ns() - t0 < 500000000LL || passes < 3)) {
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
  if (fixed_passes > 0) CALLGRIND_DUMP_STATS;
  std::printf("  %-34s %8.2f ns/point  (%zu frames, %.0f points/frame, %.1f Mpoints/s)\n", c.name, ns / static_cast<double>(points),
              frames, static_cast<double>(points) / static_cast<double>(frames), static_cast<double>(points) / ns * 1e3);
}

// The capture's payloads with their record times [ns], for the sender.
struct Recorded {
  std::vector<std::vector<std::uint8_t>> payload;
  std::vector<std::int64_t> t_ns;
};
Recorded load_recorded(const SourceConfig& c) {
  PcapPacketStream s(PcapReplayOptions{.path = c.pcap, .port = c.port, .speed = 0});
  Recorded r;
  Packet p;
  while (s.next(p, std::chrono::milliseconds(0)) == PacketStatus::kPacket) {
    r.payload.emplace_back(p.data, p.data + p.size);
    r.t_ns.push_back(p.host_time_ns);
  }
  return r;
}

// Sender process: replays the capture's payloads to 127.0.0.1:port at the
// original pacing (absolute sleeps on the record times), in a loop, for
// `seconds`. Writes one byte to `pipe_fd` when it starts sending and the
// number of datagrams sent (u64) when it is done.
[[noreturn]] void sender(const SourceConfig& cfg, int dst_port, double seconds, int pipe_fd) {
  Recorded rec = load_recorded(cfg);
  const OusterPatch patch = ouster_patch(cfg);
  const std::size_t n = rec.payload.size();
  const std::int64_t span =
      n > 1 ? (rec.t_ns.back() - rec.t_ns.front()) * static_cast<std::int64_t>(n) / static_cast<std::int64_t>(n - 1) : 100000000;
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(dst_port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::uint64_t sent = 0;
  const char go = 'S';
  if (::write(pipe_fd, &go, 1) != 1) _exit(1);
  const std::int64_t t0 = steady_ns() + 1000000;
  const auto end = t0 + static_cast<std::int64_t>(seconds * 1e9);
  for (std::size_t i = 0, pass = 0;; ++i) {
    if (i == n) {
      i = 0;
      ++pass;
    }
    const std::int64_t due = t0 + static_cast<std::int64_t>(pass) * span + (rec.t_ns[i] - rec.t_ns.front());
    if (due >= end) break;
    timespec ts{static_cast<time_t>(due / 1000000000LL), static_cast<long>(due % 1000000000LL)};
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    auto& buf = rec.payload[i];
    if (patch.active && i == 0 && pass > 0) {
      for (auto& q : rec.payload) bump_ouster_frame_id(q.data(), q.size(), patch.legacy, patch.cpp, 1);
    }
    if (::sendto(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) == static_cast<ssize_t>(buf.size()))
      ++sent;
  }
  if (::write(pipe_fd, &sent, sizeof sent) != sizeof sent) _exit(1);
  _exit(0);
}

struct ThreadUsage {
  double user_s = 0, sys_s = 0;
  long vol_switches = 0, invol_switches = 0, minor_faults = 0;
};
// This thread only (the sender is another process): user + system time and context switches.
ThreadUsage thread_usage() {
  rusage ru{};
  ::getrusage(RUSAGE_THREAD, &ru);
  ThreadUsage u;
  u.user_s = static_cast<double>(ru.ru_utime.tv_sec) + static_cast<double>(ru.ru_utime.tv_usec) * 1e-6;
  u.sys_s = static_cast<double>(ru.ru_stime.tv_sec) + static_cast<double>(ru.ru_stime.tv_usec) * 1e-6;
  u.vol_switches = ru.ru_nvcsw;
  u.invol_switches = ru.ru_nivcsw;
  u.minor_faults = ru.ru_minflt;
  return u;
}

struct LiveRun {
  std::uint64_t sent = 0, received = 0, kernel_drops = 0, lost = 0, refused = 0;
  std::size_t frames = 0, incomplete = 0, points = 0;
  double cpu_ns = 0, user_s = 0, sys_s = 0, wall_s = 0;
  long wakeups = 0, preempted = 0, faults = 0;
  double share() const { return 100.0 * cpu_ns * 1e-9 / wall_s; }
};

double load1() {
  double l = 0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = 0;
    std::fclose(f);
  }
  return l;
}

// One live run: the sender process replays the capture at its original rate;
// this thread receives (and, with decode, decodes and assembles frames). The
// CPU is this thread's own (CLOCK_THREAD_CPUTIME_ID, user + system), from
// the sender's first datagram until the last one sent was received (or 300 ms
// after the sender finished, when some were lost).
struct LiveOptions {
  UdpOptions udp;
  bool hold = true;
  int timeout_ms = 100;  // pipeline.cpp's ingest loop
};

LiveRun live_run(const Case& c, double seconds, bool decode, const LiveOptions& lo) {
  // The sender is forked before the receiver allocates anything: a fork after
  // it would share the receiver's buffers copy-on-write, and every first write
  // to them would page-fault inside the measurement.
  int pfd[2], port_pipe[2];
  if (::pipe(pfd) != 0 || ::pipe(port_pipe) != 0) std::exit(1);
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pfd[0]);
    ::close(port_pipe[1]);
    int dst = 0;
    if (::read(port_pipe[0], &dst, sizeof dst) != sizeof dst) _exit(1);
    sender(c.cfg, dst, seconds, pfd[1]);
  }
  ::close(pfd[1]);
  ::close(port_pipe[0]);
  UdpOptions uo = lo.udp;
  uo.bind_address = "127.0.0.1";
  uo.port = 0;
  auto stream = std::make_unique<UdpPacketStream>(uo);
  const int port = stream->port();
  UdpPacketStream* raw = stream.get();
  std::unique_ptr<DecodingFrameSource> src;
  if (decode) src = make_udp_frame_source(std::move(stream), make_decoder(c.cfg), DecodingSourceOptions{}, lo.hold);
  const std::chrono::milliseconds timeout(lo.timeout_ms);
  if (::write(port_pipe[1], &port, sizeof port) != sizeof port) std::exit(1);
  ::close(port_pipe[1]);
  char go = 0;
  if (::read(pfd[0], &go, 1) != 1) std::exit(1);
  LiveRun r;
  Frame f;
  // The consumer's frame as a long-running one's is: its buffers sized and touched (no first-touch page faults).
  if (src) {
    f.points.reserve(src->max_points_per_frame());
    for (std::size_t i = 0; i < src->max_points_per_frame(); ++i) f.points.push_back(0, 0, 0);
  }
  Packet p;
  const ThreadUsage u0 = thread_usage();
  const auto w0 = steady_ns();
  const auto c0 = thread_cpu_ns();
  const auto sender_end = w0 + static_cast<std::int64_t>((seconds + 0.05) * 1e9);
  bool sender_done = false;
  std::int64_t give_up = 0;
  for (;;) {
    if (decode) {
      if (src->next(f, timeout) == SourceStatus::kFrame) {
        ++r.frames;
        r.points += f.points.size();
      }
      r.received = src->counters().packets_received.load();
    } else if (raw->next(p, timeout) == PacketStatus::kPacket) {
      ++r.received;
    }
    if (!sender_done && steady_ns() >= sender_end) {
      if (::read(pfd[0], &r.sent, sizeof r.sent) != sizeof r.sent) std::exit(1);  // blocks until the sender is done
      sender_done = true;
      give_up = steady_ns() + 300000000LL;
    }
    if (sender_done && (r.received >= r.sent || steady_ns() >= give_up)) break;
  }
  r.cpu_ns = static_cast<double>(thread_cpu_ns() - c0);
  r.wall_s = static_cast<double>(steady_ns() - w0) * 1e-9;
  const ThreadUsage u1 = thread_usage();
  r.user_s = u1.user_s - u0.user_s;
  r.sys_s = u1.sys_s - u0.sys_s;
  r.wakeups = u1.vol_switches - u0.vol_switches;
  r.preempted = u1.invol_switches - u0.invol_switches;
  r.faults = u1.minor_faults - u0.minor_faults;
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(pfd[0]);
  r.kernel_drops = raw->kernel_drops();
  if (src) {
    const auto& k = src->counters();
    r.incomplete = k.frames_incomplete.load();
    r.lost = k.packets_dropped.load();
    r.refused = k.refused_total();
  }
  return r;
}

// Each case `runs` times, the median run by CPU share reported (the machine is shared: single runs are noisy).
void bench_live(const Case& c, double seconds, int runs, bool decode, const LiveOptions& uo) {
  std::vector<LiveRun> rs;
  std::string shares;
  for (int i = 0; i < runs; ++i) {
    rs.push_back(live_run(c, seconds, decode, uo));
    char b[32];
    std::snprintf(b, sizeof b, "%s%.2f", i ? " " : "", rs.back().share());
    shares += b;
  }
  std::vector<LiveRun> sorted = rs;
  std::sort(sorted.begin(), sorted.end(), [](const LiveRun& a, const LiveRun& b) { return a.share() < b.share(); });
  const LiveRun& m = sorted[sorted.size() / 2];
  std::uint64_t missing = 0;
  for (const auto& r : rs) missing += r.sent - std::min(r.sent, r.received);
  const double pps = static_cast<double>(m.received) / m.wall_s;
  std::printf("  %-34s %-7s %5.2f %% median of [%s] (load %.2f)\n", c.name, decode ? "decode" : "receive", m.share(),
              shares.c_str(), load1());
  std::printf("      median run: %llu/%llu datagrams (%.0f/s), not received in all runs %llu, kernel drops %llu",
              static_cast<unsigned long long>(m.received), static_cast<unsigned long long>(m.sent), pps,
              static_cast<unsigned long long>(missing), static_cast<unsigned long long>(m.kernel_drops));
  if (decode) {
    std::printf(", decoder lost %llu, refused %llu, %zu frames (%zu incomplete), %.2f Mpoints/s",
                static_cast<unsigned long long>(m.lost), static_cast<unsigned long long>(m.refused), m.frames, m.incomplete,
                static_cast<double>(m.points) / m.wall_s * 1e-6);
  }
  std::printf(
      "\n      user %.3f s + sys %.3f s in %.2f s, %ld wake-ups (%.0f/s, %.1f datagrams each), %ld preempted, %ld page faults; "
      "%.2f us CPU per datagram\n",
      m.user_s, m.sys_s, m.wall_s, m.wakeups, static_cast<double>(m.wakeups) / m.wall_s,
      m.wakeups > 0 ? static_cast<double>(m.received) / static_cast<double>(m.wakeups) : 0.0, m.preempted, m.faults,
      m.received > 0 ? m.cpu_ns * 1e-3 / static_cast<double>(m.received) : 0.0);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const char* data_env = std::getenv("RT_DATA_DIR");
  fs::path data =
      data_env != nullptr && *data_env != '\0' ? fs::path(data_env) : fs::path(RT_SOURCE_DIR) / ".." / "shared" / "data";
  double udp_seconds = 10.0;
  int runs = 3, decode_passes = 0;
  bool do_decode = true, do_live = true;
  std::string only;
  LiveOptions uo;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--udp-seconds" && i + 1 < argc) udp_seconds = std::atof(argv[++i]);
    else if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--coalesce-us" && i + 1 < argc) uo.udp.coalesce_us = std::atoi(argv[++i]);
    else if (a == "--timeout-ms" && i + 1 < argc) uo.timeout_ms = std::max(1, std::atoi(argv[++i]));
    else if (a == "--no-hold") uo.hold = false;
    else if (a == "--batch" && i + 1 < argc) uo.udp.batch = std::max(1, std::atoi(argv[++i]));
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--decode-passes" && i + 1 < argc) decode_passes = std::atoi(argv[++i]);
    else if (a == "--no-decode") do_decode = false;
    else if (a == "--no-live") do_live = false;
    else data = argv[i];
  }
  if (!fs::exists(data)) {
    std::fprintf(stderr, "bench-ingest: no shared data at %s\n", data.string().c_str());
    return 1;
  }
  const fs::path o = data / "ouster-sdk", n = data / "nebula";
  std::vector<Case> cases = {
      {"Ouster OS-2-128 RNG19 (1 frame)",
       pcap_cfg(SensorFamily::kOuster, o / "OS-2-128-U1_v2.3.0_1024x10.pcap", o / "OS-2-128-U1_v2.3.0_1024x10.json", 7502)},
      {"Ouster OS-1-128 RNG15 (3 frames)",
       pcap_cfg(SensorFamily::kOuster, o / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap", o / "OS-1-128_v2.3.0_1024x10.json", 7502)},
      {"Ouster OS-1-32 LEGACY",
       pcap_cfg(SensorFamily::kOuster, o / "OS-1-32-G_v2.1.1_1024x10.pcap", o / "OS-1-32-G_v2.1.1_1024x10.json", 7502)},
      {"Velodyne VLS-128", pcap_cfg(SensorFamily::kVelodyne, n / "velodyne_vls128/DERIVED_velodyne_vls128_from_bag.pcap",
                                    n / "velodyne_vls128/VLS128.yaml", 2368)},
      {"Velodyne VLP-16 dual", pcap_cfg(SensorFamily::kVelodyne, n / "velodyne_vlp16/DERIVED_velodyne_vlp16_from_bag.pcap",
                                        n / "velodyne_vlp16/VLP16.yaml", 2368)},
      {"Hesai Pandar64 dual", pcap_cfg(SensorFamily::kHesai, n / "hesai_pandar64/DERIVED_hesai_pandar64_from_bag.pcap",
                                       n / "hesai_pandar64/Pandar64.csv", 2368)},
      {"Hesai PandarXT32 dual", pcap_cfg(SensorFamily::kHesai, n / "hesai_pandarxt32/DERIVED_hesai_pandarxt32_from_bag.pcap",
                                         n / "hesai_pandarxt32/PandarXT32.csv", 2368)},
      {"Hesai Pandar40P", pcap_cfg(SensorFamily::kHesai, n / "hesai_pandar40p/DERIVED_hesai_pandar40p_from_bag.pcap",
                                   n / "hesai_pandar40p/Pandar40P.csv", 2368)},
  };
  cases[3].cfg.velodyne_model = "VLS128";
  cases[4].cfg.velodyne_model = "VLP16";
  cases[5].cfg.hesai_model = "Pandar64";
  cases[6].cfg.hesai_model = "PandarXT32";
  cases[7].cfg.hesai_model = "Pandar40P";
  auto wanted = [&](const Case& c) {
    return fs::exists(c.cfg.pcap) && (only.empty() || std::strstr(c.name, only.c_str()) != nullptr);
  };
  if (do_decode) {
    std::printf("decode + frame assembly (packets in memory, one thread):\n");
    for (const auto& c : cases) {
      if (wanted(c)) bench_decode(c, decode_passes);
    }
  }
  if (!do_live) return 0;
  std::printf(
      "live UDP on loopback at the capture's original rate, %.0f s per run, median of %d runs, coalesce %d us, hold %s, batch "
      "%d, timeout %d ms:\n",
      udp_seconds, runs, uo.udp.coalesce_us, uo.hold ? "on" : "off", uo.udp.batch, uo.timeout_ms);
  // The two high-rate sensors (1.3 and 1.9 Mpoints/s) with and without decode, then lower-rate ones.
  for (int i : {0, 3}) {
    if (!wanted(cases[static_cast<std::size_t>(i)])) continue;
    bench_live(cases[static_cast<std::size_t>(i)], udp_seconds, runs, true, uo);
    bench_live(cases[static_cast<std::size_t>(i)], udp_seconds, runs, false, uo);
  }
  for (int i : {2, 4, 7}) {
    if (wanted(cases[static_cast<std::size_t>(i)])) bench_live(cases[static_cast<std::size_t>(i)], udp_seconds, runs, true, uo);
  }
  return 0;
}
