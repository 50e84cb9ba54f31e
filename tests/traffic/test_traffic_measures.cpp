// TrafficMeasures on hand-made object lists with known answers; each case
// has a control that the feature under test changes.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "traffic/traffic_scene.hpp"

using rt::EventKind;
using rt::ObjectClass;
using namespace rt::test;

namespace {

constexpr auto kCar = static_cast<std::size_t>(ObjectClass::kCar);
constexpr auto kTruck = static_cast<std::size_t>(ObjectClass::kTruck);
constexpr auto kPed = static_cast<std::size_t>(ObjectClass::kPedestrian);

rt::TrafficConfig one_line(double heading_deg) {
  rt::TrafficConfig c;
  c.intervals_s = {60.0};
  c.lines.push_back({"L", {10.0, -5.0}, {10.0, 5.0}, heading_deg});
  return c;
}

rt::TrafficZone zone(const char* name, rt::TrafficZone::Kind kind, std::vector<std::array<double, 2>> v) {
  rt::TrafficZone z;
  z.name = name;
  z.kind = kind;
  z.vertices = std::move(v);
  return z;
}

}  // namespace

TEST_CASE("A count line counts each track once per crossing in its direction, by class", "[traffic]") {
  const std::vector<Mover> movers = {
      straight(1, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 0.0, 2.0),        // crosses +x
      straight(2, ObjectClass::kCar, 20.0, 1.0, -8.0, 0.0, 0.0, 2.0),       // crosses -x
      straight(3, ObjectClass::kTruck, 0.0, -2.0, 5.0, 0.0, 3.0, 6.0),      // crosses +x
      straight(4, ObjectClass::kPedestrian, 8.0, 3.0, 1.4, 0.0, 0.0, 3.0),  // crosses +x
      straight(5, ObjectClass::kCar, 0.0, 4.0, 4.0, 0.0, 0.0, 2.0),         // stops short of the line
  };
  SECTION("counted direction +x") {
    rt::TrafficMeasures tm(one_line(0.0));
    const Run r = run(tm, movers, 7.0);
    const rt::ZoneStats* s = find_stats(r, "L");
    REQUIRE(s != nullptr);
    CHECK(s->kind == rt::StatsKind::kLine);
    CHECK(s->count[kCar] == 1);
    CHECK(s->count[kTruck] == 1);
    CHECK(s->count[kPed] == 1);
    CHECK(s->count_against[kCar] == 1);
    CHECK(s->speed_samples[kCar] == 1);
    CHECK(s->mean_speed[kCar] == Approx(10.0));
    CHECK(s->mean_speed[kTruck] == Approx(5.0));
  }
  SECTION("control: counted direction -x swaps them") {
    rt::TrafficMeasures tm(one_line(180.0));
    const Run r = run(tm, movers, 7.0);
    const rt::ZoneStats* s = find_stats(r, "L");
    REQUIRE(s != nullptr);
    CHECK(s->count[kCar] == 1);
    CHECK(s->mean_speed[kCar] == Approx(8.0));
    CHECK(s->count[kTruck] == 0);
    CHECK(s->count_against[kCar] == 1);
    CHECK(s->count_against[kTruck] == 1);
  }
}

TEST_CASE("A track jittering across a count line counts once", "[traffic]") {
  Mover m;
  m.id = 7;
  m.t_end = 3.0;
  // Stands on the line; its centre jumps 0.2 m across it every frame.
  m.pose = [](double t) {
    const int k = static_cast<int>(std::llround(t * 10.0));
    return Pose{k % 2 == 0 ? 9.9 : 10.1, 0.0, 0.0, 0.0};
  };
  rt::TrafficMeasures tm(one_line(0.0));
  const Run r = run(tm, {m}, 3.0);
  const rt::ZoneStats* s = find_stats(r, "L");
  REQUIRE(s != nullptr);
  CHECK(s->count[kCar] == 1);
  CHECK(s->count_against[kCar] == 1);
}

TEST_CASE("Turning movements count a track's first origin zone and the destination it enters", "[traffic]") {
  rt::TrafficConfig c;
  c.intervals_s = {60.0};
  c.zones.push_back(zone("north", rt::TrafficZone::Kind::kLane, rect(-2.0, 10.0, 2.0, 14.0)));
  c.zones.push_back(zone("east", rt::TrafficZone::Kind::kLane, rect(10.0, -2.0, 14.0, 2.0)));
  c.zones.push_back(zone("south", rt::TrafficZone::Kind::kLane, rect(-2.0, -14.0, 2.0, -10.0)));
  c.approaches.push_back({"north_east", "north", "east"});
  c.approaches.push_back({"north_south", "north", "south"});
  c.approaches.push_back({"east_north", "east", "north"});
  const std::vector<Mover> movers = {
      turning(1, 0.0, 16.0, 0.0, 0.0, 16.0, 0.0, 5.0, 0.0),   // north -> east
      turning(2, 0.0, 16.0, 0.0, 0.0, 0.0, -16.0, 5.0, 0.0),  // north -> south (one leg, straight on)
      turning(3, 16.0, 1.0, 1.0, 1.0, 1.0, 16.0, 5.0, 8.0),   // east -> north
      turning(4, 0.0, -16.0, 0.0, 0.0, 16.0, 0.0, 5.0, 8.0),  // south -> east: no approach from the south
  };
  rt::TrafficMeasures tm(c);
  const Run r = run(tm, movers, 16.0);
  const rt::ZoneStats* ne = find_stats(r, "north_east");
  const rt::ZoneStats* ns = find_stats(r, "north_south");
  const rt::ZoneStats* en = find_stats(r, "east_north");
  REQUIRE(ne != nullptr);
  REQUIRE(ns != nullptr);
  REQUIRE(en != nullptr);
  CHECK(ne->kind == rt::StatsKind::kApproach);
  CHECK(ne->count[kCar] == 1);
  CHECK(ns->count[kCar] == 1);
  CHECK(en->count[kCar] == 1);
  // Zone entries: tracks 1, 3 and 4 enter the east zone.
  const rt::ZoneStats* east = find_stats(r, "east");
  REQUIRE(east != nullptr);
  CHECK(east->count[kCar] == 3);
}

TEST_CASE("Speeds: mean and 85th percentile per class over the interval, at lines and in zones", "[traffic]") {
  rt::TrafficConfig c = one_line(0.0);
  c.zones.push_back(zone("lane", rt::TrafficZone::Kind::kLane, rect(5.0, -3.0, 15.0, 3.0)));
  std::vector<Mover> movers;
  for (int k = 1; k <= 20; ++k) {
    const double v = k;  // 1 .. 20 m/s, one car a second; each crosses x = 10 one second after it appears
    movers.push_back(
        straight(static_cast<std::uint32_t>(k), ObjectClass::kCar, 10.0 - v * 1.05, 0.0, v, 0.0, 2.0 * k, 2.0 * k + 1.9));
  }
  rt::TrafficMeasures tm(c);
  const Run r = run(tm, movers, 45.0);
  const rt::ZoneStats* line = find_stats(r, "L");
  const rt::ZoneStats* lane = find_stats(r, "lane");
  REQUIRE(line != nullptr);
  REQUIRE(lane != nullptr);
  CHECK(line->count[kCar] == 20);
  CHECK(line->speed_samples[kCar] == 20);
  CHECK(line->mean_speed[kCar] == Approx(10.5).margin(1e-4));
  CHECK(line->p85_speed[kCar] == Approx(17.0).margin(1e-4));  // nearest rank: the 17th of 20
  CHECK(lane->speed_samples[kCar] == 20);
  CHECK(lane->mean_speed[kCar] == Approx(10.5).margin(1e-4));
  CHECK(lane->p85_speed[kCar] == Approx(17.0).margin(1e-4));
  CHECK(line->speed_samples[kTruck] == 0);
}

TEST_CASE("Occupancy is the share of frames with a track inside the zone", "[traffic]") {
  rt::TrafficConfig c;
  c.intervals_s = {60.0};
  c.zones.push_back(zone("stop", rt::TrafficZone::Kind::kStopArea, rect(0.0, -2.0, 10.0, 2.0)));
  c.zones.push_back(zone("elsewhere", rt::TrafficZone::Kind::kStopArea, rect(30.0, -2.0, 40.0, 2.0)));
  // 1 m/s from x = -5: inside for 10 of the 20 s (centre in (0, 10)).
  rt::TrafficMeasures tm(c);
  const Run r = run(tm, {straight(1, ObjectClass::kCar, -5.0, 0.0, 1.0, 0.0, 0.0, 20.0)}, 20.0);
  const rt::ZoneStats* stop = find_stats(r, "stop");
  const rt::ZoneStats* elsewhere = find_stats(r, "elsewhere");
  REQUIRE(stop != nullptr);
  REQUIRE(elsewhere != nullptr);
  CHECK(stop->frames == 201);
  CHECK(stop->occupancy == Approx(0.5).margin(0.01));
  CHECK(elsewhere->occupancy == 0.0);
}

TEST_CASE("Intervals close on the clock and start over", "[traffic]") {
  rt::TrafficConfig c = one_line(0.0);
  c.intervals_s = {10.0, 60.0};
  const std::vector<Mover> movers = {
      straight(1, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 4.0, 6.0),    // crosses at t = 5 s
      straight(2, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 14.0, 16.0),  // t = 15 s
      straight(3, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 15.0, 17.0),  // t = 16 s
  };
  rt::TrafficMeasures tm(c);
  const Run r = run(tm, movers, 25.0, false);
  std::vector<const rt::ZoneStats*> ten;
  for (const auto& s : r.stats)
    if (s.interval_s == 10.0) ten.push_back(&s);
  REQUIRE(ten.size() == 2);  // [0, 10) and [10, 20) closed; [20, 30) still open
  CHECK(ten[0]->start_ns == kT0);
  CHECK(ten[0]->end_ns == kT0 + 10'000'000'000LL);
  CHECK(ten[0]->count[kCar] == 1);
  CHECK(ten[0]->frames == 100);
  CHECK(ten[1]->start_ns == kT0 + 10'000'000'000LL);
  CHECK(ten[1]->count[kCar] == 2);
  for (const auto& s : r.stats) CHECK(s.interval_s != 60.0);  // the minute is not over
}

TEST_CASE("Wrong way: a vehicle faster than wrong_way_speed against a directed lane for wrong_way_duration_s", "[traffic]") {
  rt::TrafficConfig c;
  c.intervals_s = {60.0};
  rt::TrafficZone lane = zone("eastbound", rt::TrafficZone::Kind::kLane, rect(0.0, -2.0, 60.0, 2.0));
  lane.directed = true;
  lane.heading_deg = 0.0;
  c.zones.push_back(lane);
  SECTION("against the lane at 5 m/s: one event after 0.5 s") {
    rt::TrafficMeasures tm(c);
    const Run r = run(tm, {straight(1, ObjectClass::kCar, 55.0, 0.0, -5.0, 0.0, 1.0, 8.0)}, 9.0);
    REQUIRE(count_events(r, EventKind::kWrongWay) == 1);
    CHECK(r.event_t[0] - 1.0 == Approx(0.5).margin(0.01));
    CHECK(r.events[0].value == Approx(5.0));
    CHECK(r.events[0].a.id == 1);
    CHECK(std::string(r.events[0].zone_name) == "eastbound");
    CHECK_FALSE(r.events[0].has_b);
  }
  SECTION("controls: with the lane, reversing slowly, a pedestrian, an undirected lane") {
    rt::TrafficMeasures tm(c);
    const Run r = run(tm,
                      {straight(1, ObjectClass::kCar, 5.0, 0.0, 10.0, 0.0, 0.0, 5.0),
                       straight(2, ObjectClass::kCar, 40.0, 1.0, -1.0, 0.0, 0.0, 9.0),
                       straight(3, ObjectClass::kPedestrian, 50.0, -1.0, -1.9, 0.0, 0.0, 9.0)},
                      9.0);
    CHECK(count_events(r, EventKind::kWrongWay) == 0);
    c.zones[0].directed = false;
    rt::TrafficMeasures undirected(c);
    const Run u = run(undirected, {straight(1, ObjectClass::kCar, 55.0, 0.0, -5.0, 0.0, 1.0, 8.0)}, 9.0);
    CHECK(count_events(u, EventKind::kWrongWay) == 0);
  }
}

TEST_CASE("A pedestrian on the carriageway outside a crosswalk is an event, in the crosswalk not", "[traffic]") {
  rt::TrafficConfig c;
  c.intervals_s = {60.0};
  c.zones.push_back(zone("road", rt::TrafficZone::Kind::kCarriageway, rect(-20.0, -4.0, 20.0, 4.0)));
  c.zones.push_back(zone("zebra", rt::TrafficZone::Kind::kCrosswalk, rect(-2.0, -4.0, 2.0, 4.0)));
  rt::TrafficMeasures tm(c);
  const Run r = run(tm,
                    {straight(1, ObjectClass::kPedestrian, 0.0, -6.0, 0.0, 1.4, 0.0, 9.0),  // on the zebra
                     straight(2, ObjectClass::kPedestrian, 8.0, -6.0, 0.0, 1.4, 0.0, 9.0),  // off it
                     straight(3, ObjectClass::kCar, -18.0, 2.0, 5.0, 0.0, 0.0, 7.0)},       // a car on the road
                    9.0);
  REQUIRE(count_events(r, EventKind::kPedestrianOnCarriageway) == 1);
  std::size_t i = 0;
  while (r.events[i].kind != EventKind::kPedestrianOnCarriageway) ++i;
  const rt::TrafficEvent& e = r.events[i];
  CHECK(e.a.id == 2);
  CHECK(e.a.object_class == ObjectClass::kPedestrian);
  CHECK(std::string(e.zone_name) == "road");
  // On the road from y = -4 (t = 1.43 s), reported 0.5 s later, within a frame.
  CHECK(r.event_t[i] == Approx(2.0 / 1.4 + 0.5).margin(0.11));
}

TEST_CASE("PET: two tracks crossing the same cell within pet_threshold_s", "[traffic]") {
  rt::TrafficConfig c;
  c.intervals_s = {60.0};
  c.zones.push_back(zone("junction", rt::TrafficZone::Kind::kCarriageway, rect(0.0, -20.0, 40.0, 20.0)));
  // A: along y = 0 at 10 m/s, rear leaves x = 21.4 (B's far side) at t = 2.365 s.
  // B: along x = 20.5 at 5 m/s, front reaches y = -0.9 (A's near side) at t0.
  // The point PET at a cell centre (cx, cy): t0 + (cy + 0.9) / 5 - (cx + 2.25) / 10; 0.8 s at the conflict's corner.
  auto scene = [](double t0) {
    return std::vector<Mover>{straight(1, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 0.0, 6.0),
                              straight(2, ObjectClass::kCar, 20.5, -3.15 - 5.0 * t0, 0.0, 5.0, 0.0, 6.0)};
  };
  SECTION("PET 0.8 s at the corner: reported") {
    const double t0 = 3.165;
    rt::TrafficMeasures tm(c);
    const Run r = run(tm, scene(t0), 6.0);
    REQUIRE(count_events(r, EventKind::kPet) == 1);
    const rt::TrafficEvent* e = nullptr;
    for (const auto& ev : r.events)
      if (ev.kind == EventKind::kPet) e = &ev;
    REQUIRE(e != nullptr);
    const double expected = t0 + (e->y + 0.9) / 5.0 - (e->x + 2.25) / 10.0;
    CHECK(e->value == Approx(expected).margin(0.02));
    CHECK(e->value == Approx(0.8).margin(0.2));
    CHECK(e->a.id == 1);
    CHECK(e->b.id == 2);
    CHECK(e->has_b);
    CHECK(e->a.object_class == ObjectClass::kCar);
    CHECK(std::string(e->zone_name) == "junction");
  }
  SECTION("control: B 2 s later, PET 2.8 s: none") {
    rt::TrafficMeasures tm(c);
    const Run r = run(tm, scene(5.165), 8.0);
    CHECK(count_events(r, EventKind::kPet) == 0);
  }
  SECTION("control: a car following 1 s behind in the same lane: none") {
    rt::TrafficMeasures tm(c);
    const Run r = run(tm,
                      {straight(1, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 0.0, 3.5),
                       straight(2, ObjectClass::kCar, -10.0, 0.0, 10.0, 0.0, 0.0, 3.5)},
                      3.5);
    CHECK(count_events(r, EventKind::kPet) == 0);
  }
}

TEST_CASE("TTC: constant-velocity paths of two tracks meeting within ttc_threshold_s", "[traffic]") {
  rt::TrafficConfig c;
  c.intervals_s = {60.0};
  c.zones.push_back(zone("road", rt::TrafficZone::Kind::kCarriageway, rect(-10.0, -10.0, 60.0, 10.0)));
  const std::vector<Mover> head_on = {straight(1, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 0.0, 1.0),
                                      straight(2, ObjectClass::kCar, 40.0, 0.0, -10.0, 0.0, 0.0, 1.0)};
  SECTION("head-on at 2 x 10 m/s from 40 m apart") {
    c.event_min_age_s = 0.0;  // from their first frame
    c.ttc_min_frames = 1;     // the first frame below the threshold is the event
    rt::TrafficMeasures tm(c);
    const Run r = run(tm, head_on, 1.0);
    REQUIRE(count_events(r, EventKind::kTtc) == 1);
    const rt::TrafficEvent& e = r.events[0];
    // Boxes touch when the 35.5 m between their fronts are closed at 20 m/s.
    const double true_ttc = (35.5 - 20.0 * r.event_t[0]) / 20.0;
    CHECK(e.value < 1.5);
    CHECK(e.value == Approx(true_ttc).margin(0.3));
    // The circles (three per box, radius 1.17 m) touch 0.66 m before the boxes.
    CHECK(e.value == Approx((40.0 - 3.0 - 2.0 * std::hypot(0.75, 0.9) - 20.0 * r.event_t[0]) / 20.0).margin(1e-3));
    CHECK(r.event_t[0] == Approx(0.3).margin(1e-9));  // the first frame below 1.5 s
    CHECK(e.x == Approx(20.0).margin(0.01));
    CHECK(e.has_b);
  }
  SECTION("ttc_min_frames 3 (the default): the third frame in a row below the threshold") {
    c.event_min_age_s = 0.0;
    REQUIRE(c.ttc_min_frames == 3);
    rt::TrafficMeasures tm(c);
    const Run r = run(tm, head_on, 1.0);
    REQUIRE(count_events(r, EventKind::kTtc) == 1);
    CHECK(r.event_t[0] == Approx(0.5).margin(1e-9));  // below from 0.3 s: 0.3, 0.4, 0.5
    CHECK(r.events[0].value == Approx((40.0 - 3.0 - 2.0 * std::hypot(0.75, 0.9) - 20.0 * 0.5) / 20.0).margin(1e-3));
  }
  SECTION("one frame's wrong velocity makes no event with ttc_min_frames 3, one with 1") {
    // Car 2 drives 12 m ahead of car 1 at the same speed; at 0.5 s its
    // velocity is reported reversed for one frame (a half-seen car).
    const std::vector<Mover> follow = {straight(1, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 0.0, 1.5), [] {
                                         Mover m = straight(2, ObjectClass::kCar, 12.0, 0.0, 10.0, 0.0, 0.0, 1.5);
                                         m.pose = [](double t) {
                                           const bool glitch = std::abs(t - 0.5) < 1e-6;
                                           return Pose{12.0 + 10.0 * t, 0.0, glitch ? -10.0 : 10.0, 0.0};
                                         };
                                         return m;
                                       }()};
    c.event_min_age_s = 0.0;
    rt::TrafficMeasures debounced(c);
    CHECK(count_events(run(debounced, follow, 1.5), EventKind::kTtc) == 0);
    c.ttc_min_frames = 1;
    rt::TrafficMeasures instant(c);
    const Run r = run(instant, follow, 1.5);
    REQUIRE(count_events(r, EventKind::kTtc) == 1);
    CHECK(r.event_t[0] == Approx(0.5).margin(1e-9));
  }
  SECTION("control: event_min_age_s 0.5 s, the same pair once both are followed 0.5 s") {
    c.event_min_age_s = 0.5;
    c.ttc_min_frames = 1;
    rt::TrafficMeasures tm(c);
    const Run r = run(tm, head_on, 1.0);
    REQUIRE(count_events(r, EventKind::kTtc) == 1);
    CHECK(r.event_t[0] == Approx(0.5).margin(1e-9));
    CHECK(r.events[0].value == Approx((40.0 - 3.0 - 2.0 * std::hypot(0.75, 0.9) - 20.0 * 0.5) / 20.0).margin(1e-3));
  }
  SECTION("controls: the next lane, the same speed ahead, two pedestrians") {
    rt::TrafficMeasures tm(c);
    const Run r = run(tm,
                      {straight(1, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 0.0, 1.5),
                       straight(2, ObjectClass::kCar, 40.0, 3.5, -10.0, 0.0, 0.0, 1.5),
                       straight(3, ObjectClass::kCar, 8.0, 0.0, 10.0, 0.0, 0.0, 1.5),
                       straight(4, ObjectClass::kPedestrian, 0.0, -8.0, 1.4, 0.0, 0.0, 1.5),
                       straight(5, ObjectClass::kPedestrian, 4.0, -8.0, -1.4, 0.0, 0.0, 1.5)},
                      1.5);
    CHECK(count_events(r, EventKind::kTtc) == 0);
  }
}

TEST_CASE("Map frame: zones drawn east-north take the georeferenced positions", "[traffic]") {
  rt::TrafficConfig c = one_line(0.0);
  c.frame = rt::TrafficFrame::kMap;
  rt::TrafficMeasures tm(c);
  // In the base frame the car moves along y, far from the line; in the map frame it crosses x = 10.
  Mover m = straight(1, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 0.0, 2.0);
  rt::ObjectList list;
  for (int k = 0; k <= 20; ++k) {
    const double t = k * 0.1;
    rt::TrackedObject o = object_at(m, t);
    o.state = {100.0, 5.0 + 10.0 * t, 0.0, 10.0, std::numbers::pi / 2.0, 0.0};  // base: along +y
    o.map_x = 10.0 * t;
    o.map_y = 0.0;
    o.map_yaw = 0.0;  // map: along +x (the base frame is turned 90 deg)
    list.objects = {o};
    list.sensor_stamp_ns = kT0 + static_cast<std::int64_t>(std::llround(t * 1e9));
    tm.step(list);
  }
  tm.flush();
  REQUIRE(tm.stats().size() == 1);
  CHECK(tm.stats()[0].count[kCar] == 1);
  CHECK(tm.stats()[0].mean_speed[kCar] == Approx(10.0));
}

TEST_CASE("Queue: the stopped vehicles from a stop area's front edge back, in metres and vehicles", "[traffic]") {
  rt::TrafficConfig c;
  c.intervals_s = {60.0};
  c.zones.push_back(zone("stop", rt::TrafficZone::Kind::kStopArea, rect(0.0, -2.0, 30.0, 2.0)));  // front edge x = 30
  const std::vector<Mover> movers = {
      straight(1, ObjectClass::kCar, 27.0, 0.0, 0.0, 0.0, 0.0, 10.0),   // front 29.25: 0.75 m behind the edge
      straight(2, ObjectClass::kCar, 21.5, 0.0, 0.0, 0.0, 0.0, 10.0),   // 1 m behind car 1
      straight(3, ObjectClass::kCar, 16.0, 0.0, 0.0, 0.0, 0.0, 5.0),    // 1 m behind car 2, leaves at 5 s
      straight(4, ObjectClass::kCar, 2.0, 0.0, 0.0, 0.0, 0.0, 10.0),    // 9.5 m behind car 3: not in the queue
      straight(5, ObjectClass::kCar, -10.0, 1.0, 10.0, 0.0, 0.0, 4.0),  // drives through: not queued
  };
  SECTION("queue_gap 8 m") {
    rt::TrafficMeasures tm(c);
    const Run r = run(tm, movers, 10.0);
    const rt::ZoneStats* s = find_stats(r, "stop");
    REQUIRE(s != nullptr);
    CHECK(s->queue_max_vehicles == 3);
    CHECK(s->queue_max_m == Approx(30.0 - 13.75));
    // 51 frames with three (to 13.75 m), 50 with two (to 19.25 m).
    CHECK(s->queue_mean_m == Approx((51 * 16.25 + 50 * 10.75) / 101.0).margin(1e-6));
    CHECK(s->queue_mean_vehicles == Approx((51 * 3 + 50 * 2) / 101.0).margin(1e-6));
  }
  SECTION("control: queue_gap 10 m takes the fourth car in") {
    c.queue_gap = 10.0;
    rt::TrafficMeasures tm(c);
    const Run r = run(tm, movers, 10.0);
    const rt::ZoneStats* s = find_stats(r, "stop");
    REQUIRE(s != nullptr);
    CHECK(s->queue_max_vehicles == 4);
    CHECK(s->queue_max_m == Approx(30.0 - (2.0 - 2.25)));
  }
  SECTION("control: the same cars rolling at 3 m/s make no queue") {
    std::vector<Mover> rolling;
    for (std::uint32_t id = 1; id <= 4; ++id) {
      const Mover& m = movers[id - 1];
      const Pose p = m.pose(0.0);
      rolling.push_back(straight(id, ObjectClass::kCar, p.x - 30.0, p.y, 3.0, 0.0, 0.0, 10.0));
    }
    rt::TrafficMeasures tm(c);
    const Run r = run(tm, rolling, 10.0);
    const rt::ZoneStats* s = find_stats(r, "stop");
    REQUIRE(s != nullptr);
    CHECK(s->count[kCar] == 4);
    CHECK(s->queue_max_vehicles == 0);
    CHECK(s->queue_max_m == 0.0);
  }
}

TEST_CASE("Headways and gaps between successive vehicles counted on a line", "[traffic]") {
  // Cars of 4.5 m at 10 m/s: centres cross x = 10 at 1, 3 and 6 s; fronts 0.225 s before, rears 0.225 s after.
  std::vector<Mover> movers = {
      straight(1, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 0.0, 2.0),
      straight(2, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 2.0, 4.0),
      straight(3, ObjectClass::kCar, 0.0, 0.0, 10.0, 0.0, 5.0, 7.0),
      straight(4, ObjectClass::kPedestrian, 9.0, 2.0, 1.4, 0.0, 4.0, 6.0),  // not a vehicle
      straight(5, ObjectClass::kCar, 20.0, -2.0, -10.0, 0.0, 3.5, 5.0),     // the other way
  };
  SECTION("three cars: two headways") {
    rt::TrafficMeasures tm(one_line(0.0));
    const Run r = run(tm, movers, 8.0);
    const rt::ZoneStats* s = find_stats(r, "L");
    REQUIRE(s != nullptr);
    CHECK(s->count[kCar] == 3);
    CHECK(s->headways == 2);
    CHECK(s->headway_mean_s == Approx(2.5).margin(1e-3));
    CHECK(s->headway_min_s == Approx(2.0).margin(1e-3));
    CHECK(s->gap_mean_s == Approx(2.05).margin(1e-3));
    CHECK(s->gap_min_s == Approx(1.55).margin(1e-3));
  }
  SECTION("control: a truck of 10 m first: a longer headway and a shorter gap behind it") {
    movers[0] = straight(1, ObjectClass::kTruck, 0.0, 0.0, 10.0, 0.0, 0.0, 2.0);
    rt::TrafficMeasures tm(one_line(0.0));
    const Run r = run(tm, movers, 8.0);
    const rt::ZoneStats* s = find_stats(r, "L");
    REQUIRE(s != nullptr);
    CHECK(s->headways == 2);
    // Truck front 1 - 0.5, rear 1 + 0.5; car 2 front 3 - 0.225, rear 3 + 0.225; car 3 front 6 - 0.225.
    CHECK(s->headway_min_s == Approx(2.775 - 0.5).margin(1e-3));
    CHECK(s->gap_min_s == Approx(2.775 - 1.5).margin(1e-3));
    CHECK(s->gap_mean_s == Approx((2.775 - 1.5 + 5.775 - 3.225) / 2.0).margin(1e-3));
  }
}
