// What every decoder preallocates, model by model, and restart(): a decoder
// that has decoded one stream, restarted, decodes the next as a new one would.
#include <catch2/catch.hpp>
#include <cstdio>

#include "ingest/hesai_decoder.hpp"
#include "ingest/ouster_decoder.hpp"
#include "ingest/pcap_stream.hpp"
#include "ingest/velodyne_decoder.hpp"
#include "test_support.hpp"
#include "velodyne_packets.hpp"

using namespace rt;
using rt::test::vlp16_packet;

namespace {

// Prints and checks one decoder: it preallocates its frame buffer (so that
// assembly does not page-fault) and at most two frames of its bound.
void check_memory(const ScanDecoder& d, const char* name) {
  const std::size_t frame = d.max_points_per_frame() * FrameAccumulator::kBytesPerPoint;
  const std::size_t mem = d.memory_bytes();
  std::printf("decoder memory: %-22s largest frame %8zu points, %6.1f MB; preallocated %6.1f MB (%.2f frames)\n", name,
              d.max_points_per_frame(), static_cast<double>(frame) / 1e6, static_cast<double>(mem) / 1e6,
              static_cast<double>(mem) / static_cast<double>(frame));
  INFO(name);
  CHECK(mem >= frame);
  CHECK(mem <= 2 * frame);
}

HesaiCalibration hesai_cal(int lasers) {
  HesaiCalibration cal;
  cal.origin = "test";
  for (int i = 0; i < lasers; ++i) {
    cal.elevation_deg.push_back(15.0 - 0.5 * i);
    cal.azimuth_deg.push_back(i % 3 - 1.0);
  }
  return cal;
}

VelodyneCalibration velodyne_cal(VelodyneModel m) {
  VelodyneCalibration c;
  c.origin = "test";
  for (int i = 0; i < velodyne_lasers(m); ++i)
    c.lasers.push_back({.rot_correction = 0.01 * (i % 5), .vert_correction = (i - 8) * 0.0349});
  return c;
}

OusterMetadata ouster_md(int beams, int columns, OusterProfile profile) {
  OusterMetadata m;
  m.columns_per_frame = columns;
  m.column_window = {0, columns - 1};
  m.pixels_per_column = beams;
  m.profile = profile;
  for (int i = 0; i < beams; ++i) {
    m.beam_altitude_deg.push_back(21.0 - 42.0 * i / beams);
    m.beam_azimuth_deg.push_back(i % 2 ? 1.0 : -1.0);
  }
  return m;
}

struct Decoded {
  std::vector<Frame> frames;
  std::uint64_t lost = 0, ignored = 0;
};

template <class Packets> Decoded decode(ScanDecoder& d, const Packets& packets) {
  Decoded out;
  Frame f;
  for (const auto& [bytes, host_ns] : packets) {
    (void)d.feed(bytes.data(), bytes.size(), host_ns);
    while (d.pop_frame(f)) out.frames.push_back(f);
  }
  d.flush();
  while (d.pop_frame(f)) out.frames.push_back(f);
  out.lost = d.packets_lost();
  out.ignored = d.packets_ignored();
  return out;
}

bool same(const Decoded& a, const Decoded& b) {
  if (a.frames.size() != b.frames.size() || a.lost != b.lost || a.ignored != b.ignored) return false;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const Frame &p = a.frames[i], &q = b.frames[i];
    if (p.sensor_frame_id != q.sensor_frame_id || p.stamp_ns != q.stamp_ns || p.completeness != q.completeness ||
        p.points.x != q.points.x || p.points.y != q.points.y || p.points.z != q.points.z || p.points.ring != q.points.ring ||
        p.points.t_offset_ns != q.points.t_offset_ns)
      return false;
  }
  return true;
}

using Stream = std::vector<std::pair<std::vector<std::uint8_t>, std::int64_t>>;

}  // namespace

TEST_CASE("decoders: each model preallocates one frame buffer, at most two of its largest frames", "[ingest][memory]") {
  for (int m = 0; m < 4; ++m) {
    const auto model = static_cast<VelodyneModel>(m);
    VelodyneDecoder d(model, velodyne_cal(model));
    check_memory(d, (std::string("Velodyne ") + velodyne_model_name(model)).c_str());
  }
  static const int kLasers[7] = {40, 64, 64, 128, 16, 32, 32};
  for (int m = 0; m < 7; ++m) {
    const auto model = static_cast<HesaiModel>(m);
    HesaiDecoder d(model, hesai_cal(kLasers[m]));
    check_memory(d, (std::string("Hesai ") + hesai_model_name(model)).c_str());
  }
  for (int beams : {32, 64, 128}) {
    OusterDecoder d(ouster_md(beams, 2048, OusterProfile::kRng19Rfl8Sig16Nir16Dual));
    check_memory(d, ("Ouster " + std::to_string(beams) + "x2048 dual").c_str());
  }
}

TEST_CASE("velodyne restart: a decoder restarted with another cut decodes as a new one", "[ingest][velodyne]") {
  // Stream A: 1.5 revolutions cut at 90 deg, one packet lost. Stream B: two
  // revolutions from another time base, cut at 0 deg.
  Stream a, b;
  std::uint32_t ts = 1000;
  for (int k = 0; k < 112; ++k)
    if (k != 30) a.push_back({vlp16_packet(k * 480 % 36000, ts += 1327), std::int64_t{k} * 1327000});
  ts = 900000;
  for (int k = 0; k < 150; ++k) b.push_back({vlp16_packet((k * 480 + 240) % 36000, ts += 1327), 5000000000LL + k * 1327000LL});
  SpinOptions cut90;
  cut90.cut_azimuth_deg = 90;
  VelodyneDecoder reused(VelodyneModel::kVLP16, velodyne_cal(VelodyneModel::kVLP16), cut90);
  const Decoded first = decode(reused, a);
  REQUIRE(first.frames.size() >= 2);
  REQUIRE(first.lost == 1);
  // Control: the same decoder, not restarted, carries the first stream over.
  VelodyneDecoder carried(VelodyneModel::kVLP16, velodyne_cal(VelodyneModel::kVLP16), cut90);
  (void)decode(carried, a);
  const Decoded control = decode(carried, b);

  reused.restart(SpinOptions{});
  const Decoded again = decode(reused, b);
  VelodyneDecoder fresh(VelodyneModel::kVLP16, velodyne_cal(VelodyneModel::kVLP16));
  const Decoded expected = decode(fresh, b);
  REQUIRE(expected.frames.size() >= 2);
  CHECK(same(again, expected));
  CHECK_FALSE(same(control, expected));
}

TEST_CASE("hesai restart: a decoder restarted with another cut decodes a recording as a new one", "[ingest][hesai][data]") {
  const auto dir = rt::test::shared_data() / "nebula" / "hesai_pandar64";
  RT_REQUIRE_DATA(dir);
  Stream packets;
  PcapPacketStream s(PcapReplayOptions{.path = (dir / "DERIVED_hesai_pandar64_from_bag.pcap").string(), .port = 2368, .speed = 0});
  Packet p;
  while (s.next(p, std::chrono::milliseconds(0)) == PacketStatus::kPacket)
    packets.push_back({std::vector<std::uint8_t>(p.data, p.data + p.size), p.host_time_ns});
  REQUIRE(packets.size() > 100);
  const Stream head(packets.begin(), packets.begin() + static_cast<std::ptrdiff_t>(packets.size() / 3));
  const auto cal = load_hesai_calibration((dir / "Pandar64.csv").string());
  SpinOptions cut200;
  cut200.cut_azimuth_deg = 200;
  HesaiDecoder reused(HesaiModel::kPandar64, cal, cut200);
  (void)decode(reused, head);
  HesaiDecoder carried(HesaiModel::kPandar64, cal, cut200);
  (void)decode(carried, head);
  const Decoded control = decode(carried, packets);

  reused.restart(SpinOptions{});
  const Decoded again = decode(reused, packets);
  HesaiDecoder fresh(HesaiModel::kPandar64, cal);
  const Decoded expected = decode(fresh, packets);
  REQUIRE(expected.frames.size() >= 2);
  CHECK(same(again, expected));
  CHECK_FALSE(same(control, expected));
}
