// The traffic measures scored against ground truth (eval/traffic_eval.hpp):
// a recording equal to the truth meets every target; a missed car, a speed
// off by 1.8 km/h and a missed wrong-way driver are each found.
#include <catch2/catch.hpp>

#include <string>

#include "eval/recording_page.hpp"
#include "eval/traffic_eval.hpp"
#include "eval/traffic_view.hpp"

namespace {

using rt::ObjectClass;

rt::TrafficConfig site() {
  rt::TrafficConfig c;
  c.lines.push_back({"L", {10.0, -3.5}, {10.0, 0.0}, 0.0});
  rt::TrafficZone lane;
  lane.name = "lane";
  lane.kind = rt::TrafficZone::Kind::kLane;
  lane.directed = true;
  lane.heading_deg = 0.0;
  lane.vertices = {{0.0, -3.5}, {20.0, -3.5}, {20.0, 0.0}, {0.0, 0.0}};
  c.zones.push_back(lane);
  return c;
}

// Cars at 10 m/s along y = -1.75 entering at x = 0 at 0, 2 and 4 s; with
// `wrong_way`, a fourth drives -x through the lane from 9 s (more than 1.5 s
// after the last car: no PET).
std::vector<rt::eval::TruthFrame> truth(bool wrong_way) {
  std::vector<rt::eval::TruthFrame> out;
  for (int k = 0; k <= 120; ++k) {
    rt::eval::TruthFrame f;
    f.frame = k;
    f.stamp = 1'700'000'040.0 + 0.1 * k;
    const double t = 0.1 * k;
    for (int i = 0; i < 3; ++i) {
      const double x = 10.0 * (t - 2.0 * i);
      if (x < -2.0 || x > 22.0) continue;
      rt::eval::TruthObject o;
      o.id = i + 1;
      o.cls = ObjectClass::kCar;
      o.x = x;
      o.y = -1.75;
      o.l = 4.5;
      o.w = 1.8;
      o.h = 1.5;
      o.vx = 10.0;
      o.hits = 100;
      f.objects.push_back(o);
    }
    const double xw = 22.0 - 9.0 * (t - 9.0);
    if (wrong_way && t >= 9.0 && xw > -2.0) {
      rt::eval::TruthObject o;
      o.id = 9;
      o.cls = ObjectClass::kCar;
      o.x = xw;
      o.y = -1.75;
      o.l = 4.5;
      o.w = 1.8;
      o.h = 1.5;
      o.yaw = 3.14159265358979;
      o.vx = -9.0;
      o.hits = 100;
      f.objects.push_back(o);
    }
    out.push_back(std::move(f));
  }
  return out;
}

// The truth as a recording, changed by `edit` (return false: drop the object).
template <class F> std::vector<rt::eval::TrackFrame> recording(const std::vector<rt::eval::TruthFrame>& gt, F edit) {
  std::vector<rt::eval::TrackFrame> out;
  for (const auto& g : gt) {
    rt::eval::TrackFrame f;
    f.frame = g.frame;
    f.stamp = g.stamp;
    for (const auto& o : g.objects) {
      rt::eval::TrackObject t;
      t.id = 100 + o.id;
      t.cls = o.cls;
      t.confirmed = 1;
      t.x = o.x;
      t.y = o.y;
      t.l = o.l;
      t.w = o.w;
      t.h = o.h;
      t.yaw = o.yaw;
      t.vx = o.vx;
      t.vy = o.vy;
      if (edit(t)) f.objects.push_back(t);
    }
    out.push_back(std::move(f));
  }
  return out;
}

const rt::eval::TrafficRow* row(const rt::eval::TrafficScore& s, const std::string& zone, const std::string& measure) {
  for (const auto& r : s.rows)
    if (r.zone == zone && r.measure == measure && (r.cls.empty() || r.cls == "car")) return &r;
  return nullptr;
}

}  // namespace

TEST_CASE("traffic eval: a recording equal to the truth meets every target", "[eval][traffic]") {
  const auto gt = truth(true);
  const rt::eval::EvalOptions opt;
  const auto s = rt::eval::score_traffic(rt::eval::traffic_of_truth(site(), gt),
                                         rt::eval::traffic_of_tracks(site(), recording(gt, [](auto&) { return true; }), opt));
  CHECK(s.checked > 0);
  CHECK(s.met == s.checked);
  CHECK(s.events_true == 1);
  CHECK(s.events_missed == 0);
  CHECK(s.events_false == 0);
  const auto* count = row(s, "L", "count");
  REQUIRE(count != nullptr);
  CHECK(count->truth == 3);
  CHECK(count->measured == 3);
  CHECK(rt::eval::traffic_table(s).find("traffic targets met") != std::string::npos);
  CHECK(rt::eval::traffic_json(s).find("\"met\"") != std::string::npos);
}

TEST_CASE("traffic eval: a missed car, a speed off by 1.8 km/h and a missed wrong-way driver are found", "[eval][traffic]") {
  const rt::eval::EvalOptions opt;
  SECTION("car 2 never tracked: the count misses by one") {
    const auto gt = truth(false);
    const auto s =
        rt::eval::score_traffic(rt::eval::traffic_of_truth(site(), gt),
                                rt::eval::traffic_of_tracks(site(), recording(gt, [](auto& t) { return t.id != 102; }), opt));
    const auto* count = row(s, "L", "count");
    REQUIRE(count != nullptr);
    CHECK(count->truth == 3);
    CHECK(count->measured == 2);
    CHECK_FALSE(count->ok);
    CHECK(s.met < s.checked);
  }
  SECTION("speeds 0.5 m/s high: the mean speed misses, the counts do not") {
    const auto gt = truth(false);
    const auto s =
        rt::eval::score_traffic(rt::eval::traffic_of_truth(site(), gt), rt::eval::traffic_of_tracks(site(),
                                                                                                    recording(gt,
                                                                                                              [](auto& t) {
                                                                                                                t.vx += 0.5;
                                                                                                                return true;
                                                                                                              }),
                                                                                                    opt));
    const auto* speed = row(s, "L", "mean_speed_kmh");
    REQUIRE(speed != nullptr);
    CHECK(speed->measured - speed->truth == Approx(1.8));
    CHECK_FALSE(speed->ok);
    const auto* count = row(s, "L", "count");
    REQUIRE(count != nullptr);
    CHECK(count->ok);
  }
  SECTION("the wrong-way driver not tracked: one event missed, none false") {
    const auto gt = truth(true);
    const auto s =
        rt::eval::score_traffic(rt::eval::traffic_of_truth(site(), gt),
                                rt::eval::traffic_of_tracks(site(), recording(gt, [](auto& t) { return t.id != 109; }), opt));
    CHECK(s.events_true == 1);
    CHECK(s.events_missed == 1);
    CHECK(s.events_false == 0);
  }
}

TEST_CASE("traffic view: the labels count as the recording goes, the events keep their time", "[eval][traffic]") {
  const auto gt = truth(true);
  const auto tracks = recording(gt, [](auto&) { return true; });
  const auto tl = rt::eval::traffic_timeline(site(), tracks, rt::eval::EvalOptions{});
  REQUIRE(tl.zones.size() == 2);
  CHECK(tl.zones[0].kind == "line");
  CHECK(tl.zones[1].kind == "lane");
  REQUIRE(tl.labels.size() == tracks.size());
  CHECK(tl.labels[5][0] == "L: 0 (0 against)");   // 0.5 s: the first car is at x = 5
  CHECK(tl.labels[60][0] == "L: 3 (0 against)");  // 6 s: all three have crossed
  REQUIRE(tl.events.size() == 1);
  CHECK(tl.events[0].kind == "wrong_way");
  CHECK(tl.events[0].t >= gt[90].stamp);
}

TEST_CASE("traffic view: the replay page carries the zones, each frame's counts and the events", "[eval][traffic]") {
  const auto gt = truth(true);
  const auto tracks = recording(gt, [](auto&) { return true; });
  const auto tl = rt::eval::traffic_timeline(site(), tracks, rt::eval::EvalOptions{});
  const std::string with = rt::eval::recording_html(tracks, {}, "t", &tl);
  const std::string without = rt::eval::recording_html(tracks, {}, "t");
  CHECK(with.find("\"zones\":[{") != std::string::npos);
  CHECK(with.find("L: 3 (0 against)") != std::string::npos);
  CHECK(with.find("wrong_way 9.00 m/s") != std::string::npos);
  CHECK(without.find("\"zones\":") == std::string::npos);
  CHECK(without.find("L: 3 (0 against)") == std::string::npos);
}
