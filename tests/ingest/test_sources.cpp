// Packet sources and the PCD path: pcap/pcapng replay (port filter, pacing,
// loop), live UDP on loopback, PCD read/write and the PCD folder source.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "ingest/capture_export.hpp"
#include "ingest/decoding_frame_source.hpp"
#include "ingest/frame_source_factory.hpp"
#include "ingest/ouster_decoder.hpp"
#include "ingest/pcap_stream.hpp"
#include "ingest/pcd_io.hpp"
#include "ingest/udp_stream.hpp"
#include "ouster_packets.hpp"
#include "test_support.hpp"

using namespace rt;
using namespace std::chrono_literals;

namespace {
std::size_t count_packets(PcapPacketStream& s, std::size_t size = 0) {
  Packet p;
  std::size_t n = 0;
  while (s.next(p, 1000ms) == PacketStatus::kPacket)
    if (size == 0 || p.size == size) ++n;
  return n;
}
}  // namespace

TEST_CASE("pcap: port filter, classic pcap and pcapng", "[ingest][pcap][data]") {
  const auto root = rt::test::shared_data();
  const auto ng = root / "velocity-report-hesai40p/sample_packet.pcapng";
  RT_REQUIRE_DATA(root / "rust-lidar-utils");
  RT_REQUIRE_DATA(ng);  // both before any check: the test runs whole or is skipped
  {
    // velodyne_vlp16.pcap: 84 data packets (2368) + 16 position packets (8308).
    PcapPacketStream all(PcapReplayOptions{.path = (root / "rust-lidar-utils/velodyne_vlp16.pcap").string(), .speed = 0});
    CHECK(count_packets(all) == 100);
    PcapPacketStream data(
        PcapReplayOptions{.path = (root / "rust-lidar-utils/velodyne_vlp16.pcap").string(), .port = 2368, .speed = 0});
    CHECK(count_packets(data, 1206) == 84);
    PcapPacketStream pos(
        PcapReplayOptions{.path = (root / "rust-lidar-utils/velodyne_vlp16.pcap").string(), .port = 8308, .speed = 0});
    CHECK(count_packets(pos, 512) == 16);
  }
  PcapPacketStream s(PcapReplayOptions{.path = ng.string(), .port = 2369, .speed = 0});
  Packet p;
  REQUIRE(s.next(p, 0ms) == PacketStatus::kPacket);
  CHECK(p.size == 1266);
  CHECK(p.dst_port == 2369);
  CHECK(p.host_time_ns > 1757548800LL * 1000000000LL);  // recorded 2025-09-11
  CHECK(s.next(p, 0ms) == PacketStatus::kEnd);
  CHECK_THROWS_WITH(PcapPacketStream(PcapReplayOptions{.path = "/nonexistent.pcap"}), Catch::Contains("/nonexistent.pcap"));
}

TEST_CASE("pcap: original pacing, speed factor and loop", "[ingest][pcap][data]") {
  const auto root = rt::test::shared_data();
  const auto file = root / "ouster-sdk/OS-1-32-G_v2.1.1_1024x10.pcap";  // 64 packets over ~0.1 s
  RT_REQUIRE_DATA(file);
  auto run = [&](double speed) {
    PcapPacketStream s(PcapReplayOptions{.path = file.string(), .speed = speed});
    const auto t0 = std::chrono::steady_clock::now();
    Packet p;
    std::int64_t first = -1, last = 0;
    int n = 0;
    for (;;) {
      const auto st = s.next(p, 5ms);
      if (st == PacketStatus::kEnd) break;
      if (st != PacketStatus::kPacket) continue;
      if (first < 0) first = p.host_time_ns;
      last = p.host_time_ns;
      ++n;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::tuple{wall, static_cast<double>(last - first) * 1e-9, n};
  };
  // Pacing holds packets back until their time: a loaded machine only delays
  // them, so the wall time is checked from below. That speed 0 does not pace
  // is checked without a clock: a stream that paces says "not yet" to a zero
  // timeout, one that does not never does.
  const auto [w1, span, n1] = run(1.0);
  CHECK(n1 == 64);
  CHECK(w1 >= span * 0.95);
  const auto [w4, span4, n4] = run(4.0);
  CHECK(n4 == 64);
  CHECK(w4 >= span4 / 4 * 0.95);
  // Speed 4 takes a quarter of speed 1's floor: w4 >= w1 needs ~70 ms more
  // delay in the 4x run than in the other (the pacing sleeps to an absolute
  // schedule, so delays do not add up). Kept: without a clock nothing tells
  // 4x from 1x.
  CHECK(w4 < w1);
  const auto not_yet = [&](double speed) {
    PcapPacketStream s(PcapReplayOptions{.path = file.string(), .speed = speed});
    Packet p;
    int waits = 0, n = 0;
    for (PacketStatus st; (st = s.next(p, 0ms)) != PacketStatus::kEnd;) {
      if (st == PacketStatus::kPacket) ++n;
      else ++waits;
    }
    return std::pair{n, waits};
  };
  const auto [n0, waits0] = not_yet(0.0);
  CHECK(n0 == 64);
  CHECK(waits0 == 0);  // speed 0: every packet at once
  const auto [n1b, waits1] = not_yet(1.0);
  CHECK(n1b == 64);
  CHECK(waits1 > 0);  // speed 1: held back
  PcapPacketStream loop(PcapReplayOptions{.path = file.string(), .speed = 0, .loop = true});
  Packet p;
  std::int64_t prev = 0;
  bool monotonic = true;
  for (int i = 0; i < 200; ++i) {
    REQUIRE(loop.next(p, 0ms) == PacketStatus::kPacket);
    monotonic = monotonic && p.host_time_ns > prev;
    prev = p.host_time_ns;
  }
  CHECK(monotonic);  // record time keeps increasing across loops
}

namespace {
// Byte offsets of every record of a classic pcap file (24-byte file header,
// 16-byte record headers: ts_sec, ts_frac, caplen, len, little-endian).
std::vector<std::size_t> pcap_record_offsets(const std::string& bytes) {
  std::vector<std::size_t> out;
  std::size_t at = 24;
  while (at + 16 <= bytes.size()) {
    std::uint32_t caplen = 0;
    std::memcpy(&caplen, bytes.data() + at + 8, 4);
    if (at + 16 + caplen > bytes.size()) break;
    out.push_back(at);
    at += 16 + caplen;
  }
  return out;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

struct Replayed {
  std::vector<std::size_t> frame_points;
  std::int64_t damaged_at = -1;
  std::string damage;
};

Replayed replay_frames(const std::filesystem::path& pcap, const std::filesystem::path& cal) {
  SourceConfig c;
  c.type = SourceType::kPcap;
  c.family = SensorFamily::kVelodyne;
  c.velodyne_model = "VLP16";
  c.pcap = pcap.string();
  c.metadata = cal.string();
  c.replay_speed = 0;
  c.port = 2368;
  auto src = make_frame_source(c);
  Replayed r;
  Frame f;
  for (SourceStatus st; (st = src->next(f, 100ms)) != SourceStatus::kEnd;)
    if (st == SourceStatus::kFrame) r.frame_points.push_back(f.points.size());
  r.damaged_at = src->counters().damaged_at_byte.load();
  r.damage = src->damage();
  return r;
}
}  // namespace

TEST_CASE("pcap: a truncated or corrupted capture names the first bad record's offset, frames before it kept",
          "[ingest][pcap][data]") {
  const auto dir = rt::test::shared_data() / "nebula/velodyne_vlp16";
  RT_REQUIRE_DATA(dir);
  const std::string whole = slurp(dir / "DERIVED_velodyne_vlp16_from_bag.pcap");
  const auto records = pcap_record_offsets(whole);
  REQUIRE(records.size() > 500);
  const auto tmp = std::filesystem::temp_directory_path() / ("rt_pcap_damage_" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  const auto cal = dir / "VLP16.yaml";

  const Replayed full = replay_frames(dir / "DERIVED_velodyne_vlp16_from_bag.pcap", cal);
  CHECK(full.damaged_at == -1);
  CHECK(full.damage.empty());
  REQUIRE(full.frame_points.size() >= 3);

  // The record where the damage starts: in the third revolution.
  const std::size_t bad = records[records.size() * 3 / 4];
  spit(tmp / "clean.pcap", whole.substr(0, bad));  // ends cleanly before that record
  const Replayed clean = replay_frames(tmp / "clean.pcap", cal);
  CHECK(clean.damaged_at == -1);
  REQUIRE(clean.frame_points.size() >= 2);

  // Cut off in the middle of the record's data.
  spit(tmp / "cut.pcap", whole.substr(0, bad + 16 + 300));
  const Replayed cut = replay_frames(tmp / "cut.pcap", cal);
  CHECK(cut.damaged_at == static_cast<std::int64_t>(bad));
  CHECK_THAT(cut.damage, Catch::StartsWith("byte " + std::to_string(bad) + " (record "));
  CHECK(cut.frame_points == clean.frame_points);  // every frame before it, the same

  // Cut off in the middle of the record's header.
  spit(tmp / "cut_header.pcap", whole.substr(0, bad + 7));
  const Replayed cut_header = replay_frames(tmp / "cut_header.pcap", cal);
  CHECK(cut_header.damaged_at == static_cast<std::int64_t>(bad));
  CHECK(cut_header.frame_points == clean.frame_points);

  // A corrupted record header (a captured length no capture can have) in the
  // middle of the file: the replay ends there too.
  std::string corrupt = whole;
  const std::uint32_t huge = 0x7FFFFFFFU;
  std::memcpy(corrupt.data() + bad + 8, &huge, 4);
  spit(tmp / "corrupt.pcap", corrupt);
  const Replayed bad_header = replay_frames(tmp / "corrupt.pcap", cal);
  CHECK(bad_header.damaged_at == static_cast<std::int64_t>(bad));
  CHECK(bad_header.frame_points == clean.frame_points);
  std::printf("damaged capture: %s\n", bad_header.damage.c_str());
  std::filesystem::remove_all(tmp);
}

TEST_CASE("pcap: link-layer parsing refuses junk without reading out of bounds", "[ingest][pcap]") {
  std::vector<std::uint8_t> f(60, 0);
  UdpView v;
  CHECK_FALSE(extract_udp(1, f.data(), 10, v));
  f[12] = 0x08;  // IPv4
  f[14] = 0x45;
  f[23] = 17;
  f[14 + 20 + 2] = 0x09;  // dst port 0x0940 = 2368
  f[14 + 20 + 3] = 0x40;
  f[14 + 20 + 5] = 8 + 10;  // UDP length: 10 B payload
  CHECK(extract_udp(1, f.data(), f.size(), v));
  CHECK(v.size == 10);
  CHECK(v.dst_port == 2368);
  f[14 + 20 + 5] = 200;  // longer than captured
  CHECK_FALSE(extract_udp(1, f.data(), f.size(), v));
  f[14 + 20 + 5] = 18;
  f[14 + 6] = 0x20;  // more fragments
  CHECK_FALSE(extract_udp(1, f.data(), f.size(), v));
  CHECK(v.fragment);
}

TEST_CASE("udp: loopback receive with kernel stamps and batching", "[ingest][udp]") {
  UdpOptions uo;
  uo.bind_address = "127.0.0.1";
  uo.port = 0;
  uo.receive_buffer_bytes = 1 << 20;
  uo.batch = 8;
  UdpPacketStream s(uo);
  REQUIRE(s.port() > 0);
  CHECK(s.effective_receive_buffer() > 0);
  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(s.port()));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::vector<std::uint8_t> payload(1206);
  for (int i = 0; i < 20; ++i) {
    payload[0] = static_cast<std::uint8_t>(i);
    ::sendto(tx, payload.data(), payload.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  }
  ::close(tx);
  Packet p;
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  const std::int64_t now_ns = now.tv_sec * 1000000000LL + now.tv_nsec;
  for (int i = 0; i < 20; ++i) {
    REQUIRE(s.next(p, 1000ms) == PacketStatus::kPacket);
    CHECK(p.size == 1206);
    CHECK(p.data[0] == i);
    CHECK(std::llabs(p.host_time_ns - now_ns) < 5000000000LL);
  }
  CHECK(s.next(p, 10ms) == PacketStatus::kTimeout);
  CHECK(s.kernel_drops() == 0);
  uo.bind_address = "not-an-ip";
  CHECK_THROWS_WITH(UdpPacketStream(uo), Catch::Contains("not-an-ip"));
}

namespace {
// A live stream with nothing to receive: waits like UdpPacketStream's coalescing
// sleep (at most 1.5 ms, at most the timeout), counting its calls.
class IdleStream final : public PacketStream {
 public:
  int calls = 0;
  PacketStatus next(Packet&, std::chrono::milliseconds timeout) override {
    ++calls;
    std::this_thread::sleep_for(std::min<std::chrono::microseconds>(timeout, 1500us));
    return PacketStatus::kTimeout;
  }
};
class NoFrames final : public ScanDecoder {
 public:
  std::optional<RefusalReason> feed(const std::uint8_t*, std::size_t, std::int64_t) noexcept override { return std::nullopt; }
  bool pop_frame(Frame&) noexcept override { return false; }
  void flush() noexcept override {}
  std::uint64_t packets_lost() const noexcept override { return 0; }
  std::uint64_t packets_ignored() const noexcept override { return 0; }
  std::size_t max_points_per_frame() const noexcept override { return 0; }
  std::size_t memory_bytes() const noexcept override { return 0; }
  std::string describe() const override { return "none"; }
};
}  // namespace

TEST_CASE("decoding source: waits out its timeout, no polling loop before the deadline", "[ingest][udp]") {
  auto stream = std::make_unique<IdleStream>();
  IdleStream* idle = stream.get();
  DecodingFrameSource src(std::move(stream), std::make_unique<NoFrames>(), DecodingSourceOptions{});
  Frame f;
  for (int i = 0; i < 5; ++i) {
    idle->calls = 0;
    CHECK(src.next(f, 5ms) == SourceStatus::kTimeout);
    // 5 ms in waits of 1.5 ms: 4 or 5 calls. The remaining fraction of a
    // millisecond once became a zero timeout, polled until the deadline.
    CHECK(idle->calls <= 6);
  }
}

TEST_CASE("udp hold: a few wake-ups a frame, the frame still delivered within the coalescing wait", "[ingest][udp]") {
  // A small Ouster sensor at 10 Hz on loopback: 32 packets a frame, one every 3.125 ms.
  constexpr int kBeams = 4, kCols = 512, kCpp = 16, kPkts = kCols / kCpp, kFrames = 14;
  const auto md = parse_ouster_metadata(rt::test::small_ouster_metadata(kBeams, kCols, kCpp));
  for (const bool hold : {true, false}) {
    INFO("hold " << hold);
    UdpOptions uo;
    uo.bind_address = "127.0.0.1";
    uo.port = 0;
    uo.receive_buffer_bytes = 1 << 20;
    auto stream = std::make_unique<UdpPacketStream>(uo);
    const int port = stream->port();
    auto src = make_udp_frame_source(std::move(stream), std::make_unique<OusterDecoder>(md), DecodingSourceOptions{}, hold);
    std::thread sender([port] {
      const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
      sockaddr_in to{};
      to.sin_family = AF_INET;
      to.sin_port = htons(static_cast<std::uint16_t>(port));
      to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      auto next = std::chrono::steady_clock::now();
      for (int f = 0; f < kFrames; ++f) {
        for (int k = 0; k < kPkts; ++k) {
          const auto p = rt::test::rng19_packet(kBeams, kCpp, static_cast<std::uint16_t>(f), k * kCpp, 10000);
          std::this_thread::sleep_until(next += std::chrono::microseconds(3125));
          ::sendto(tx, p.data(), p.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
        }
      }
      ::close(tx);
    });
    Frame f;
    int frames = 0;
    std::vector<std::int64_t> delivery_ms;
    long switches = 0;
    for (int tries = 0; frames < kFrames - 1 && tries < 100; ++tries) {
      rusage r0{};
      ::getrusage(RUSAGE_THREAD, &r0);
      if (src->next(f, 100ms) != SourceStatus::kFrame) continue;
      rusage r1{};
      ::getrusage(RUSAGE_THREAD, &r1);
      timespec now{};
      clock_gettime(CLOCK_REALTIME, &now);
      ++frames;
      CHECK(f.completeness == 1.0F);
      // From the frame's last datagram (kernel stamp) to its delivery, past the
      // first frames (the hold starts once the data rate is measured).
      if (frames > 4) {
        delivery_ms.push_back((now.tv_sec * 1000000000LL + now.tv_nsec - f.last_packet_host_ns) / 1000000);
        switches += r1.ru_nvcsw - r0.ru_nvcsw;
      }
    }
    sender.join();
    CHECK(frames == kFrames - 1);
    // The coalescing wait is 5 ms. A hold that waited for the next frame would
    // deliver every frame ~100 ms late; a loaded machine delays single frames.
    // So the median is checked, against a third of a frame.
    REQUIRE(delivery_ms.size() >= 5);
    std::sort(delivery_ms.begin(), delivery_ms.end());
    const auto median_ms = delivery_ms[delivery_ms.size() / 2];
    CHECK(median_ms < 33);
    const double per_frame = static_cast<double>(switches) / (frames - 4);
    std::printf("udp hold %d: %.1f wake-ups a frame, median delivery %lld ms (worst %lld) after the last datagram\n",
                hold ? 1 : 0, per_frame, static_cast<long long>(median_ms), static_cast<long long>(delivery_ms.back()));
    if (hold) {
      CHECK(per_frame < 8.0);  // ~3 (without the hold ~20: a 100 ms frame in 5 ms waits)
    } else {
      CHECK(per_frame > 12.0);
    }
  }
}

TEST_CASE("pcd: binary round trip, ascii read, folder source", "[ingest][pcd]") {
  const auto dir = std::filesystem::temp_directory_path() / ("rt_pcd_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  PointCloud c;
  for (int i = 0; i < 100; ++i)
    c.push_back(0.5F * static_cast<float>(i), -1.0F * static_cast<float>(i), 2.0F, 7.0F, static_cast<std::uint16_t>(i % 16),
                1000U * i);
  write_pcd((dir / "0001.pcd").string(), c);
  write_pcd((dir / "0002.pcd").string(), c);
  PointCloud r;
  read_pcd((dir / "0001.pcd").string(), r);
  REQUIRE(r.size() == 100);
  CHECK(r.x[99] == 49.5F);
  CHECK(r.ring[17] == 1);
  CHECK(r.t_offset_ns[3] == 3000U);
  {
    std::ofstream a(dir / "ascii.txt");
    a << "VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n"
         "1 2 3 0\nnan nan nan 0\n4 5 6 0\n";
  }
  read_pcd((dir / "ascii.txt").string(), r);
  REQUIRE(r.size() == 2);  // the NaN point is skipped
  CHECK(r.z[1] == 6.0F);
  CHECK_THROWS_WITH(parse_pcd("FIELDS a b\nDATA ascii\n", "m.pcd", r), Catch::Contains("m.pcd") && Catch::Contains("x, y, z"));
  CHECK_THROWS_WITH(parse_pcd("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 5\nDATA binary\nabc", "s.pcd", r),
                    Catch::Contains("shorter"));

  SourceConfig cfg;
  cfg.type = SourceType::kPcd;
  cfg.pcd_folder = dir.string();
  cfg.pcd_rate_hz = 0.0;
  auto src = make_frame_source(cfg);
  Frame f;
  int n = 0;
  for (SourceStatus st; (st = src->next(f, 100ms)) != SourceStatus::kEnd;) {  // a slow build may time out: go on
    if (st != SourceStatus::kFrame) continue;
    CHECK(f.points.size() == 100);
    ++n;
  }
  CHECK(n == 2);  // ascii.txt is not a .pcd
  std::filesystem::remove_all(dir);
  cfg.pcd_folder = dir.string();
  CHECK_THROWS_WITH(make_frame_source(cfg), Catch::Contains(dir.string()));
}

TEST_CASE("export: capture -> PCD per frame, sensor and base frame", "[ingest][export][data]") {
  const auto root = rt::test::shared_data();
  RT_REQUIRE_DATA(root / "ouster-sdk");
  const auto dir = std::filesystem::temp_directory_path() / ("rt_export_test_" + std::to_string(::getpid()));
  SourceConfig src;
  src.type = SourceType::kPcap;
  src.replay_speed = 0;
  src.pcap = (root / "ouster-sdk/OS-1-32-G_v2.1.1_1024x10.pcap").string();
  src.metadata = (root / "ouster-sdk/OS-1-32-G_v2.1.1_1024x10.json").string();
  ExportOptions ex;
  ex.out_dir = (dir / "sensor").string();
  const auto r = export_frames_to_pcd(src, ex);
  CHECK(r.frames == 1);
  CHECK(r.refused == 0);
  ex.out_dir = (dir / "base").string();
  ex.mounting = MountingConfig{.height = 5.0, .roll_deg = 0, .pitch_deg = 0, .yaw_deg = 0};
  CHECK(export_frames_to_pcd(src, ex).frames == 1);
  PointCloud s, b;
  for (const auto& e : std::filesystem::directory_iterator(dir / "sensor")) read_pcd(e.path().string(), s);
  for (const auto& e : std::filesystem::directory_iterator(dir / "base")) read_pcd(e.path().string(), b);
  REQUIRE(s.size() == r.points);
  REQUIRE(b.size() == s.size());
  CHECK(b.z[10] == Approx(s.z[10] + 5.0F));
  CHECK(b.x[10] == Approx(s.x[10]));
  std::filesystem::remove_all(dir);
  src.metadata = "/nonexistent/m.json";
  CHECK_THROWS_WITH(export_frames_to_pcd(src, ex), Catch::Contains("/nonexistent/m.json"));
}
