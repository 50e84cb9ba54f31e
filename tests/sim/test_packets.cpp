// Packets and captures: an independent decode of our packets reproduces the
// ray hits, the returns on each actor equal its `hits`, the same seed gives the
// same bytes, and libpcap reads the capture.
#include <pcap/pcap.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "reference_decoder.hpp"
#include "sim/capture_writer.hpp"
#include "sim/ouster_packets.hpp"
#include "sim/simulator.hpp"

namespace {

rt::sim::Scenario test_scene(const std::string& preset, rt::sim::UdpProfile profile) {
  rt::sim::Scenario sc;
  sc.seed = 99;
  sc.duration_s = 2.0;
  sc.sensor.preset = preset;
  sc.sensor.profile = profile;
  sc.effects.range_noise_m = 0.02;
  sc.effects.dropout = 0.01;
  sc.effects.shake.peak_accel = 0.0;
  sc.poles = {{9, 3, 0.15, 5}};
  sc.trees = {{14, -6, 0.15, 2.5, 1.8, 0.3, 0.5, 0.3}};
  rt::sim::ActorSpec car;
  car.id = 1;
  car.cls = rt::ObjectClass::kCar;
  car.speed = 8;
  car.waypoints = {{5, -1.5, -1, 0}, {40, -1.5, -1, 0}};
  rt::sim::ActorSpec ped;
  ped.id = 2;
  ped.cls = rt::ObjectClass::kPedestrian;
  ped.l = 0.6;
  ped.w = 0.6;
  ped.h = 1.75;
  ped.speed = 1.4;
  ped.waypoints = {{12, 6, -1, 0}, {12, -6, -1, 0}};
  rt::sim::ActorSpec truck;
  truck.id = 3;
  truck.cls = rt::ObjectClass::kTruck;
  truck.l = 10;
  truck.w = 2.5;
  truck.h = 3.6;
  truck.yaw_deg = 90;
  truck.waypoints = {{20, 8, -1, 0}};  // parked
  sc.actors = {car, ped, truck};
  return sc;
}

bool inside(const rt::sim::ActorTruth& a, const std::array<double, 3>& p, double margin) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  const double dx = p[0] - a.x, dy = p[1] - a.y;
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  // Above the ground plane (z = 0 here): returns of the ground around the box are not the actor's.
  return std::abs(lx) <= a.l / 2 + margin && std::abs(ly) <= a.w / 2 + margin && p[2] > a.z - a.h / 2 + 0.0006 &&
         p[2] <= a.z + a.h / 2 + margin;
}

}  // namespace

TEST_CASE("packets: an independent decode (manual's layout + xyz formula) reproduces the ray hits", "[sim][packets]") {
  for (const auto& [preset, profile] :
       {std::pair{"os1-128", rt::sim::UdpProfile::kRng19Rfl8Sig16Nir16},
        std::pair{"e1r", rt::sim::UdpProfile::kRng19Rfl8Sig16Nir16}, std::pair{"os1-128", rt::sim::UdpProfile::kLegacy}}) {
    INFO(preset << (profile == rt::sim::UdpProfile::kLegacy ? " LEGACY" : " RNG19"));
    auto sc = test_scene(preset, profile);
    if (profile == rt::sim::UdpProfile::kLegacy) sc.mounting = rt::MountingConfig{4.0, 0.0, 10.0, 25.0};  // another pose too
    rt::sim::Simulator sim(sc);
    sim.set_keep_points(true);
    const auto meta = rt::test::parse_meta(rt::sim::metadata_json(sim.sensor()));
    CHECK(meta.port == 7502);
    CHECK(meta.prod_sn == std::to_string(sim.scenario().sensor.serial));
    rt::sim::FrameRender f;
    rt::sim::PacketBatch batch;
    sim.render(7, f);
    rt::sim::encode_frame_packets(sim.sensor(), f, batch);
    std::vector<rt::test::RefPixel> px;
    int valid_cols = 0;
    for (std::size_t i = 0; i < batch.count(); ++i) {
      const auto info = rt::test::decode_packet(meta, sim.scenario().mounting, batch.packet(i), batch.packet_size, px);
      if (profile != rt::sim::UdpProfile::kLegacy) {
        CHECK(info.packet_type == 1);
        CHECK(info.init_id == meta.init_id);
        CHECK(std::to_string(info.serial) == meta.prod_sn);
      }
      CHECK(info.frame_id == 7);
      valid_cols += info.valid_columns;
    }
    CHECK(valid_cols == meta.win1 - meta.win0 + 1);
    std::size_t returns = 0;
    for (const auto r : f.range_mm) returns += r != 0 ? 1U : 0U;
    REQUIRE(px.size() == returns);
    REQUIRE(returns > 5000);
    double worst = 0;
    const std::int64_t period = sim.sensor().frame_period_ns();
    for (const auto& p : px) {
      const auto i = static_cast<std::size_t>((p.mid - meta.win0) * meta.px + p.beam);
      CHECK(p.range_mm == f.range_mm[i]);
      CHECK(p.ts == f.rotation_start_ns + period * p.mid / meta.cols);
      for (std::size_t q = 0; q < 3; ++q) worst = std::max(worst, std::abs(p.base[q] - f.point_base[i * 3 + q]));
    }
    CHECK(worst < 1e-6);  // [m]: the decoder lands exactly on the (quantised) hit
    CHECK(f.stamp_ns == f.rotation_start_ns + period * meta.win0 / meta.cols);
  }
}

TEST_CASE("packets: returns inside each truth box equal its hits (no rolling shutter, no noise)", "[sim][packets]") {
  auto sc = test_scene("e1r", rt::sim::UdpProfile::kRng19Rfl8Sig16Nir16);
  sc.effects.rolling_shutter = false;
  sc.effects.range_noise_m = 0.0;
  rt::sim::Simulator sim(sc);
  const auto meta = rt::test::parse_meta(rt::sim::metadata_json(sim.sensor()));
  for (const std::int64_t k : {3, 10, 15}) {
    rt::sim::FrameRender f;
    rt::sim::PacketBatch batch;
    sim.render(k, f);
    rt::sim::encode_frame_packets(sim.sensor(), f, batch);
    std::vector<rt::test::RefPixel> px;
    for (std::size_t i = 0; i < batch.count(); ++i)
      rt::test::decode_packet(meta, sc.mounting, batch.packet(i), batch.packet_size, px);
    REQUIRE(f.truth.size() == 3);
    for (const auto& a : f.truth) {
      int in = 0;
      for (const auto& p : px) in += inside(a, p.base, 0.005) ? 1 : 0;
      INFO("frame " << k << " actor " << a.id);
      CHECK(a.hits > 10);
      CHECK(in == a.hits);
    }
  }
}

TEST_CASE("packets: rolling shutter smears a moving car, shake moves the ground", "[sim][packets]") {
  auto sc = test_scene("e1r", rt::sim::UdpProfile::kRng19Rfl8Sig16Nir16);
  sc.effects.range_noise_m = 0.0;
  sc.effects.dropout = 0.0;
  rt::sim::Simulator rolling(sc);
  sc.effects.rolling_shutter = false;
  rt::sim::Simulator still(sc);
  rt::sim::FrameRender a, b;
  rolling.render(5, a);
  still.render(5, b);
  CHECK(a.range_mm != b.range_mm);
  sc.effects.shake.peak_accel = 2.0;
  rt::sim::Simulator shaken(sc);
  rt::sim::FrameRender c;
  shaken.render(5, c);
  int changed = 0;
  for (std::size_t i = 0; i < b.range_mm.size(); ++i)
    changed += (b.hit[i] == rt::sim::kHitGround && c.range_mm[i] != b.range_mm[i]) ? 1 : 0;
  CHECK(changed > 1000);
}

TEST_CASE("determinism: the same seed gives the same bytes, another seed does not", "[sim][determinism]") {
  auto run = [](std::uint64_t seed) {
    auto sc = test_scene("e1r", rt::sim::UdpProfile::kRng19Rfl8Sig16Nir16);
    sc.seed = seed;
    sc.effects.shake.peak_accel = 2.0;
    rt::sim::Simulator sim(sc);
    std::vector<std::uint8_t> bytes;
    std::string gt;
    rt::sim::FrameRender f;
    rt::sim::PacketBatch b;
    for (std::int64_t k = 0; k < 4; ++k) {
      sim.render(k, f);
      rt::sim::encode_frame_packets(sim.sensor(), f, b);
      bytes.insert(bytes.end(), b.bytes.begin(), b.bytes.end());
      gt += rt::sim::ground_truth_line(f);
    }
    return std::pair{bytes, gt};
  };
  const auto a = run(5), b = run(5), c = run(6);
  CHECK(a.first == b.first);
  CHECK(a.second == b.second);
  CHECK(a.first != c.first);
}

TEST_CASE("capture: libpcap reads the capture, UDP to port 7502, times = sensor times", "[sim][pcap]") {
  const auto path = (std::filesystem::temp_directory_path() / "rt_sim_test_capture.pcap").string();
  rt::sim::Simulator sim(test_scene("os1-128", rt::sim::UdpProfile::kRng19Rfl8Sig16Nir16));
  rt::sim::FrameRender f;
  rt::sim::PacketBatch batch;
  sim.render(0, f);
  rt::sim::encode_frame_packets(sim.sensor(), f, batch);
  {
    rt::sim::PcapWriter w(path);
    for (std::size_t i = 0; i < batch.count(); ++i)
      w.write_udp(batch.packet(i), batch.packet_size, batch.release_ns[i], 7502, 7502);
  }
  char err[PCAP_ERRBUF_SIZE];
  pcap_t* p = pcap_open_offline(path.c_str(), err);
  REQUIRE(p != nullptr);
  CHECK(pcap_datalink(p) == DLT_EN10MB);
  pcap_pkthdr* h = nullptr;
  const u_char* data = nullptr;
  std::size_t n = 0;
  while (pcap_next_ex(p, &h, &data) == 1) {
    REQUIRE(h->caplen == 14 + 20 + 8 + batch.packet_size);
    CHECK(data[12] == 0x08);
    CHECK(data[23] == 17);
    CHECK((data[36] << 8 | data[37]) == 7502);
    CHECK(std::equal(data + 42, data + 42 + batch.packet_size, batch.packet(n)));
    const std::int64_t t_us = static_cast<std::int64_t>(h->ts.tv_sec) * 1000000 + h->ts.tv_usec;
    CHECK(t_us == batch.release_ns[n] / 1000);
    ++n;
  }
  pcap_close(p);
  CHECK(n == batch.count());
  CHECK(n == static_cast<std::size_t>(682 / 16 - 341 / 16 + 1));  // packets 21..42 hold the window
  std::filesystem::remove(path);
}

TEST_CASE("ground truth line: schema and values", "[sim][truth]") {
  rt::sim::Simulator sim(test_scene("e1r", rt::sim::UdpProfile::kRng19Rfl8Sig16Nir16));
  rt::sim::FrameRender f;
  sim.render(2, f);
  const auto j = nlohmann::json::parse(rt::sim::ground_truth_line(f));
  CHECK(j.at("frame") == 2);
  CHECK(j.at("stamp").get<double>() == Approx(static_cast<double>(f.stamp_ns) * 1e-9));
  REQUIRE(j.at("actors").size() == 3);
  const auto& car = j.at("actors")[0];
  for (const char* k : {"id", "class", "x", "y", "z", "l", "w", "h", "yaw", "vx", "vy", "hits"}) CHECK(car.contains(k));
  CHECK(car.at("class") == "car");
  CHECK(car.at("z").get<double>() == Approx(0.75));
}

TEST_CASE("scene: walls end at their height, an actor appearing mid-sweep is seen by the later columns", "[sim][geometry]") {
  rt::sim::Scenario sc;
  sc.effects.range_noise_m = 0.0;
  sc.effects.dropout = 0.0;
  sc.walls = {{6, -8, 6, 8, 3.0, 0.3}};  // across the view, 6 m ahead
  rt::sim::ActorSpec car;
  car.cls = rt::ObjectClass::kCar;
  car.speed = 5;
  car.waypoints = {{3, -1, -1, 0}, {3, 5, -1, 0}};
  rt::sim::Simulator probe(sc);
  const double period = 1.0 / sc.sensor.frame_rate_hz;
  const double window_s = static_cast<double>(probe.sensor().column_offset_ns(probe.sensor().window_last) -
                                              probe.sensor().column_offset_ns(probe.sensor().window_first)) *
                          1e-9;
  const double stamp0 = static_cast<double>(probe.sensor().column_offset_ns(probe.sensor().window_first)) * 1e-9;
  car.start_s = 2 * period + stamp0 + 0.5 * window_s;  // frame 2, half-way through the sweep
  sc.actors = {car};
  rt::sim::Simulator sim(sc);
  sim.set_keep_points(true);
  rt::sim::FrameRender f;
  sim.render(2, f);
  double zmax = -1;
  int car_px = 0;
  for (std::size_t i = 0; i < f.hit.size(); ++i) {
    if (f.range_mm[i] == 0) continue;
    if (f.hit[i] == rt::sim::kHitStatic) zmax = std::max(zmax, f.point_base[i * 3 + 2]);
    if (f.hit[i] == 0) ++car_px;
  }
  CHECK(zmax > 2.8);
  CHECK(zmax <= 3.0 + 1e-3);
  CHECK(f.truth.empty());  // not there yet at the frame's stamp ...
  CHECK(car_px > 20);      // ... but the later columns see it
}

TEST_CASE("write_capture: the three files of roadside-sim, and the same bytes twice", "[sim][pcap]") {
  const auto dir = std::filesystem::temp_directory_path() / "rt_sim_write_capture";
  auto sc = test_scene("e1r", rt::sim::UdpProfile::kRng19Rfl8Sig16Nir16);
  sc.duration_s = 1.0;
  const auto st = rt::sim::write_capture(sc, (dir / "a").string(), {3});
  rt::sim::write_capture(sc, (dir / "b").string());
  CHECK(st.frames == 10);
  CHECK(st.packets == 10 * (416 / 16 - 208 / 16 + 1));
  for (const char* f : {"capture.pcap", "metadata.json", "ground_truth.jsonl"}) {
    REQUIRE(std::filesystem::exists(dir / "a" / f));
    std::ifstream x(dir / "a" / f, std::ios::binary), y(dir / "b" / f, std::ios::binary);
    const std::string sx((std::istreambuf_iterator<char>(x)), {}), sy((std::istreambuf_iterator<char>(y)), {});
    CHECK(sx == sy);
  }
  CHECK(std::filesystem::file_size(dir / "a" / "frame_3.pcd") > 1000);
  std::ifstream gt(dir / "a" / "ground_truth.jsonl");
  int lines = 0;
  for (std::string l; std::getline(gt, l);) ++lines;
  CHECK(lines == 10);
  std::filesystem::remove_all(dir);
}
