// Hesai: angle-correction CSVs, the nebula recordings against nebula's
// reference clouds, and the velocity.report Pandar40P pcapng packet.
#include <catch2/catch.hpp>
#include <cstdio>

#include "ingest/frame_source_factory.hpp"
#include "ingest/hesai_decoder.hpp"
#include "ingest/pcap_stream.hpp"
#include "ingest/pcd_io.hpp"
#include "point_match.hpp"
#include "test_support.hpp"

using namespace rt;

namespace {
struct Case {
  const char* folder;
  const char* model;
  const char* csv;
  const char* reference;  // nullptr: held back
  std::size_t ref_points;
  double min_range, max_range;
  double min_match;
};
// Parameters from each folder's SOURCE.txt (nebula's decoder tests). Frames
// are cut per channel at its corrected azimuth, as nebula does (before that,
// cutting by block azimuth, the QT64 with its +-8.7 deg channel offsets gave
// 0.9951 / 0.9950: every miss within 9 deg of the cut). Measured, ours in
// reference / reference in ours: Pandar40P 1.0000 / 1.0000, Pandar64 1.0000 /
// 1.0000, PandarQT64 1.0000 / 1.0000, PandarQT128 0.9999 / 1.0000, PandarXT16
// 1.0000 / 1.0000, PandarXT32M 1.0000 / 1.0000.
const Case kCases[] = {
    {"hesai_pandar40p", "Pandar40P", "Pandar40P.csv", "1673400149711850138.pcd", 56762, 0.3, 200, 0.999},
    {"hesai_pandar64", "Pandar64", "Pandar64.csv", "1673403880898440686.pcd", 93591, 0.3, 200, 0.999},
    {"hesai_pandarqt64", "PandarQT64", "PandarQT64.csv", "1673401196087570870.pcd", 34158, 0.1, 60, 0.999},
    {"hesai_pandarqt128", "PandarQT128", "PandarQT128.csv", "1730273789174759609.pcd", 73560, 0.3, 300, 0.999},
    {"hesai_pandarxt16", "PandarXT16", "PandarXT16.csv", "1732848128093928016.pcd", 26287, 0.05, 120, 0.999},
    {"hesai_pandarxt32", "PandarXT32", "PandarXT32.csv", nullptr, 63021, 0.05, 120, 0.999},
    {"hesai_pandarxt32m", "PandarXT32M", "PandarXT32M.csv", "1660893203292679064.pcd", 13574, 0.5, 300, 0.999},
};
}  // namespace

TEST_CASE("hesai calibration: bad files are named", "[ingest][hesai]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(load_hesai_calibration("/nonexistent/h.csv"), Contains("/nonexistent/h.csv"));
  CHECK_THROWS_WITH(parse_hesai_calibration("Channel,Elevation,Azimuth\n", "e.csv"), Contains("e.csv") && Contains("no channel"));
  CHECK_THROWS_WITH(parse_hesai_calibration("1,2,3\n3,4,5\n", "o.csv"), Contains("out of order"));
  CHECK_THROWS_WITH(HesaiDecoder(HesaiModel::kPandar64, parse_hesai_calibration("1,2,3\n", "s.csv")),
                    Contains("the Pandar64 has 64"));
}

TEST_CASE("hesai nebula recordings: no refusals, reference clouds matched", "[ingest][hesai][data]") {
  const auto root = rt::test::shared_data() / "nebula";
  RT_REQUIRE_DATA(root);
  for (const auto& c : kCases) {
    const auto dir = root / c.folder;
    INFO(c.folder);
    REQUIRE(std::filesystem::exists(dir));  // the data folder is there: a missing case is an error, not a skip
    SourceConfig cfg;
    cfg.type = SourceType::kPcap;
    cfg.family = SensorFamily::kHesai;
    cfg.hesai_model = c.model;
    cfg.metadata = (dir / c.csv).string();
    cfg.pcap = (dir / (std::string("DERIVED_") + c.folder + "_from_bag.pcap")).string();
    cfg.replay_speed = 0;
    cfg.port = 2368;
    cfg.min_range_m = c.min_range;
    cfg.max_range_m = c.max_range;
    auto src = make_frame_source(cfg);
    std::vector<Frame> frames;
    Frame f;
    for (SourceStatus st;
         (st = src->next(f, std::chrono::milliseconds(100))) != SourceStatus::kEnd;)  // a slow build may time out: go on
      if (st == SourceStatus::kFrame) frames.push_back(f);
    CHECK(src->counters().refused_total() == 0);
    REQUIRE_FALSE(frames.empty());  // frames.front() below
    int whole = 0;
    for (const auto& fr : frames) whole += fr.completeness >= 0.999F;
    CHECK(whole >= 1);
    if (std::string(c.model) != "PandarQT128") CHECK(frames.front().time_source == TimeSource::kSensor);  // the tail's UTC
    if (std::string(c.model) == "PandarQT128") CHECK(frames.front().time_source == TimeSource::kHost);
    if (c.reference == nullptr) {
      // No reference: plausible point counts for the scene: nebula's count of
      // the held-back cloud, more when dual-return pairs differ (we keep both).
      bool plausible = false;
      for (const auto& fr : frames)
        plausible = plausible || (fr.completeness >= 0.999F && fr.points.size() > c.ref_points * 7 / 10 &&
                                  fr.points.size() < c.ref_points * 23 / 10);
      CHECK(plausible);
      continue;
    }
    PointCloud ref;
    read_pcd((dir / c.reference).string(), ref);
    REQUIRE(ref.size() == c.ref_points);
    // nebula writes Hesai clouds in the sensor's native frame (y forward,
    // x right); ours is x forward, y left: the same points turned 90 deg about z.
    double best_a = 0, best_b = 0;
    for (const auto& fr : frames) {
      if (fr.points.size() < ref.size() / 2 || fr.points.size() > ref.size() * 3) continue;
      PointCloud turned = fr.points;
      for (std::size_t i = 0; i < turned.size(); ++i) {
        turned.x[i] = -fr.points.y[i];
        turned.y[i] = fr.points.x[i];
      }
      const double a = rt::test::fraction_matched(turned, ref, 0.01F);
      const double b = rt::test::fraction_matched(ref, turned, 0.01F);
      if (std::min(a, b) > std::min(best_a, best_b)) {
        best_a = a;
        best_b = b;
      }
    }
    std::printf("%s: ours in reference %.4f, reference in ours %.4f\n", c.model, best_a, best_b);
    CHECK(best_a >= c.min_match);
    CHECK(best_b >= c.min_match);
  }
}

TEST_CASE("hesai Pandar40P with UDP sequence: the velocity.report pcapng packet decodes", "[ingest][hesai][data]") {
  const auto dir = rt::test::shared_data() / "velocity-report-hesai40p";
  RT_REQUIRE_DATA(dir);
  HesaiDecoder d(HesaiModel::kPandar40P, load_hesai_calibration((dir / "Pandar40P_Angle Correction File.csv").string()));
  PcapPacketStream s(PcapReplayOptions{.path = (dir / "sample_packet.pcapng").string(), .port = 2369, .speed = 0});
  Packet p;
  REQUIRE(s.next(p, std::chrono::milliseconds(0)) == PacketStatus::kPacket);
  REQUIRE(p.size == 1266);
  CHECK_FALSE(d.feed(p.data, p.size, p.host_time_ns).has_value());
  d.flush();
  Frame f;
  REQUIRE(d.pop_frame(f));
  CHECK(f.points.size() > 0);
  CHECK(f.points.size() <= 400);  // 10 blocks x 40 channels
  CHECK(d.feed(p.data, 1000, 0) == RefusalReason::kTooShort);
  CHECK(d.feed(p.data, 1263, 0) == RefusalReason::kWrongSize);
}
