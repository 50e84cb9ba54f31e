#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <vector>

#include "track/observer_scene.hpp"
#include "tracker_rig.hpp"
#include "track/tracker.hpp"

using rt::PointCloud;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr std::int64_t kFrameNs = 100'000'000;  // 10 Hz

struct Target {
  rt::test::SceneBox box;  // at t = 0
  double vx = 0.0, vy = 0.0;
  double t_on = 0.0, t_off = 1e9;  // [s] visible in [t_on, t_off)
  bool person = false;
};

rt::test::SceneBox at(const Target& t, double time) {
  rt::test::SceneBox b = t.box;
  b.x += t.vx * time;
  b.y += t.vy * time;
  return b;
}

struct Run {
  rt::DetectionConfig det;
  rt::TrackingConfig trk = rt::test::from_birth({});
  std::vector<rt::ObjectList> frames;
  std::vector<rt::TrackerStats> stats;
};

// Runs the tracker over `n` frames of the targets; `observe` sees every output.
void run(Run& r, const std::vector<Target>& targets, int n, unsigned seed = 1) {
  rt::Tracker tracker(r.det, r.trk, 20000);
  std::mt19937 rng(seed);
  PointCloud pc;
  pc.reserve(20000);
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.1;
    pc.clear();
    for (const Target& tg : targets) {
      if (t < tg.t_on || t >= tg.t_off) continue;
      const auto b = at(tg, t);
      if (tg.person) {
        rt::test::add_person(pc, b.x, b.y, rng);
      } else {
        rt::test::add_box(pc, b, rng);
      }
    }
    rt::ObjectList out;
    rt::TrackerStats st;
    tracker.step(pc, 1'700'000'000'000'000'000 + k * kFrameNs, out, st);
    r.frames.push_back(out);
    r.stats.push_back(st);
  }
}

const rt::TrackedObject* nearest(const rt::ObjectList& l, double x, double y, double max_d = 1.5) {
  const rt::TrackedObject* best = nullptr;
  double bd = max_d;
  for (const auto& o : l.objects) {
    const double d = std::hypot(o.state[0] - x, o.state[1] - y);
    if (d < bd) {
      bd = d;
      best = &o;
    }
  }
  return best;
}
// Every frame from `first` on has two tracks, each within `radius` of its
// target, and a track id never moves to the other target.
void keeps_identities(const Run& r, const Target& a, const Target& b, std::size_t first, double radius) {
  std::map<std::uint32_t, int> owner;  // track id -> target
  for (std::size_t k = first; k < r.frames.size(); ++k) {
    const double t = static_cast<double>(k) * 0.1;
    REQUIRE(r.frames[k].objects.size() == 2);
    for (int i = 0; i < 2; ++i) {
      const auto& tg = i == 0 ? a : b;
      const auto* o = nearest(r.frames[k], tg.box.x + tg.vx * t, tg.box.y + tg.vy * t, radius);
      REQUIRE(o != nullptr);
      INFO("frame " << k << " id " << o->id);
      CHECK(owner.emplace(o->id, i).first->second == i);
    }
  }
  CHECK(owner.size() == 2);
}
}  // namespace

TEST_CASE("Tracker: a car at constant velocity: one track, velocity, heading, size, class, existence", "[track][tracker]") {
  Run r;
  Target car;
  car.box = {8.0, -6.0, 30.0 * kDeg, 4.5, 1.8, 1.5};
  car.vx = 10.0 * std::cos(30.0 * kDeg);
  car.vy = 10.0 * std::sin(30.0 * kDeg);
  run(r, {car}, 20);
  std::uint32_t id = 0;
  int above_half = -1;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    REQUIRE(r.frames[k].objects.size() == 1);
    const auto& o = r.frames[k].objects[0];
    if (k == 0) {
      id = o.id;
      CHECK(o.existence == 0.5);  // paper: the initial value
      CHECK(o.class_probs[static_cast<std::size_t>(rt::ObjectClass::kOther)] == 1.0);
      CHECK(o.state[2] == 0.0);
    }
    CHECK(o.id == id);
    if (above_half < 0 && o.existence > 0.5) above_half = static_cast<int>(k);
  }
  const auto& o = r.frames.back().objects[0];
  const auto truth = at(car, 1.9);
  CHECK(std::hypot(o.state[0] - truth.x, o.state[1] - truth.y) < 0.3);
  CHECK(std::hypot(o.state[2] - car.vx, o.state[3] - car.vy) < 0.7);
  CHECK(std::abs(std::remainder(o.state[4] - 30.0 * kDeg, 2.0 * kPi)) < 5.0 * kDeg);
  CHECK(o.dims[0] == Approx(4.5).margin(0.4));
  CHECK(o.dims[1] == Approx(1.8).margin(0.3));
  CHECK(o.object_class == rt::ObjectClass::kCar);
  CHECK(above_half >= 0);
  CHECK(above_half <= 10);
  CHECK(o.age_frames == 20);
  CHECK(o.age_s == Approx(1.9));
  CHECK(o.since_update_s == 0.0);
  CHECK(o.num_points > 50);
  // Covariance: symmetric with a positive diagonal.
  for (int i = 0; i < 6; ++i) {
    CHECK(o.covariance[static_cast<std::size_t>(i * 7)] > 0.0);
    for (int j = 0; j < 6; ++j)
      CHECK(o.covariance[static_cast<std::size_t>(i * 6 + j)] == Approx(o.covariance[static_cast<std::size_t>(j * 6 + i)]));
  }
}

TEST_CASE("Tracker: the heading is never flipped by 90/180 deg against the motion", "[track][tracker][heading]") {
  // Headings in every quadrant; a new box is born with yaw in [0, 180), so
  // half of these start 180 deg off and must be turned by the velocity, once,
  // and never again.
  for (const double yaw_deg : {-150.0, -100.0, -45.0, 10.0, 80.0, 135.0, 190.0}) {
    Run r;
    Target car;
    const double yaw = yaw_deg * kDeg;
    car.box = {16.0 - 30.0 * std::cos(yaw) * 0.25, -30.0 * std::sin(yaw) * 0.25, yaw, 4.5, 1.8, 1.5};
    car.vx = 8.0 * std::cos(yaw);
    car.vy = 8.0 * std::sin(yaw);
    run(r, {car}, 30, 3);
    int flips = 0;
    double prev = 0.0;
    for (std::size_t k = 0; k < r.frames.size(); ++k) {
      REQUIRE(r.frames[k].objects.size() == 1);
      const double h = r.frames[k].objects[0].state[4];
      if (k > 0 && std::abs(std::remainder(h - prev, 2.0 * kPi)) > 60.0 * kDeg) ++flips;
      prev = h;
      if (k >= 10) {
        INFO("yaw " << yaw_deg << " frame " << k << " heading " << h / kDeg);
        CHECK(std::abs(std::remainder(h - yaw, 2.0 * kPi)) < 8.0 * kDeg);
      }
    }
    INFO("yaw " << yaw_deg);
    CHECK(flips <= 1);  // at most the one correction after birth
  }
}

TEST_CASE("Tracker: a stationary car keeps its heading through noisy box fits", "[track][tracker][heading]") {
  Run r;
  Target car;
  car.box = {12.0, 5.0, 44.0 * kDeg, 4.0, 3.6, 1.5};  // almost square: the fit's 90 deg ambiguity
  run(r, {car}, 30, 4);
  const double h0 = r.frames[1].objects.at(0).state[4];
  for (const auto& f : r.frames) {
    REQUIRE(f.objects.size() == 1);
    CHECK(std::abs(std::remainder(f.objects[0].state[4] - h0, 2.0 * kPi)) < 10.0 * kDeg);
  }
}

rt::Lane lane(double x0, double x1, double y0, double y1, double heading_deg) {
  rt::Lane l;
  l.vertices = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  l.heading_deg = heading_deg;
  return l;
}

double heading_error_deg(const rt::TrackedObject& o, double yaw) {
  return std::abs(std::remainder(o.state[4] - yaw, 2.0 * kPi)) / kDeg;
}

// Every frame of the run has one track, within 8 degrees of `yaw`.
void holds_heading(const Run& r, double yaw) {
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    REQUIRE(r.frames[k].objects.size() == 1);
    INFO("frame " << k);
    CHECK(heading_error_deg(r.frames[k].objects[0], yaw) < 8.0);
  }
}

TEST_CASE("Tracker: a parked car takes its lane's direction, outside lanes it keeps the fit's", "[track][tracker][heading]") {
  // The fit gives the axis only: a car parked facing -x is born as +x or -x
  // by the noise of its fit. In a lane whose traffic goes -x it must be -x
  // from the first frame and stay so; with the lane going +x, +x.
  for (const double lane_deg : {180.0, 0.0}) {
    for (const double yaw_deg : {-2.0, 0.0, 3.0}) {
      Run r;
      r.trk.lanes = {lane(0.0, 40.0, 0.0, 3.5, lane_deg)};
      Target car;
      car.box = {15.0, 1.75, (lane_deg + yaw_deg) * kDeg, 4.5, 1.8, 1.5};
      run(r, {car}, 30, 11);
      INFO("lane " << lane_deg << " car " << yaw_deg);
      holds_heading(r, car.box.yaw);
    }
  }
  SECTION("outside every lane: the fit's axis, pointing away from the sensor, held") {
    // Nothing tells the direction: the box is born along its axis as the fit
    // gives it, pointing away from the sensor (tracking.birth_away_from_sensor),
    // and keeps it.
    for (const double y : {-8.0, 8.0}) {
      Run r;
      r.trk.lanes = {lane(0.0, 40.0, 20.0, 24.0, 0.0)};  // elsewhere
      Target car;
      car.box = {12.0, y, 0.5 * kPi, 4.5, 1.8, 1.5};
      run(r, {car}, 20, 12);
      REQUIRE(r.frames[0].objects.size() == 1);
      const double h0 = r.frames[0].objects[0].state[4];
      CHECK(std::abs(std::sin(h0 - car.box.yaw)) < std::sin(8.0 * kDeg));  // along the axis
      CHECK(std::cos(h0 - std::atan2(y, 12.0)) > 0.0);                     // away from the sensor
      for (const auto& f : r.frames) {
        REQUIRE(f.objects.size() == 1);
        INFO("y " << y);
        CHECK(heading_error_deg(f.objects[0], h0) < 8.0);
      }
    }
  }
}

TEST_CASE("Tracker: a car parked along the sensor's axis is born pointing away, whichever side of 0 deg its fit falls",
          "[track][tracker][heading]") {
  // No lane: the fit's [0, 180) convention has its seam at 0 deg, the
  // sensor's own axis, and a car parked along it was born 0 or 180 deg by a
  // degree of fit noise. Pointing away from the sensor, every one is born
  // within the fit's error of 0 deg and stays there.
  for (const double y : {-6.0, 3.0}) {  // a side in view (end-on, the fit has only the face's axis)
    for (const double yaw_deg : {-3.0, -1.0, 0.0, 2.0}) {
      Run r;
      Target car;
      car.box = {18.0, y, yaw_deg * kDeg, 4.6, 1.8, 1.5};
      run(r, {car}, 20, 15);
      INFO("y " << y << " yaw " << yaw_deg);
      holds_heading(r, car.box.yaw);
    }
  }
  SECTION("control: with the fit's convention a car at -3 deg is born at 177 deg") {
    Run r;
    r.trk.birth_away_from_sensor = false;
    Target car;
    car.box = {18.0, 3.0, -3.0 * kDeg, 4.6, 1.8, 1.5};
    run(r, {car}, 3, 15);
    REQUIRE(r.frames[0].objects.size() == 1);
    CHECK(heading_error_deg(r.frames[0].objects[0], car.box.yaw) > 170.0);
  }
}

TEST_CASE("Tracker: a car standing in a junction takes the direction of the nearest lane along its axis",
          "[track][tracker][heading]") {
  // The junction box (x 11.5 to 18.5) is in no lane. The road's lanes on
  // either side run along the car's axis; the side street's lane, nearer
  // (1.75 m) but across the axis, says nothing about it.
  for (const double dir_deg : {180.0, 0.0}) {
    Run r;
    r.trk.lanes = {lane(0.0, 11.5, 0.0, 3.5, dir_deg), lane(18.5, 40.0, 0.0, 3.5, dir_deg), lane(11.5, 15.0, 3.5, 30.0, -90.0)};
    Target car;
    car.box = {14.5, 1.75, (dir_deg + 2.0) * kDeg, 4.5, 1.8, 1.5};
    run(r, {car}, 20, 14);
    INFO("direction " << dir_deg);
    holds_heading(r, car.box.yaw);
  }
  SECTION("without lane_reach nothing gives the direction: the car facing -x is born pointing away (+x)") {
    Run r;
    r.trk.lane_reach = 0.0;
    r.trk.lanes = {lane(0.0, 11.5, 0.0, 3.5, 180.0), lane(18.5, 40.0, 0.0, 3.5, 180.0)};
    Target car;
    car.box = {14.5, 1.75, 182.0 * kDeg, 4.5, 1.8, 1.5};
    run(r, {car}, 3, 14);
    REQUIRE(r.frames[0].objects.size() == 1);
    CHECK(heading_error_deg(r.frames[0].objects[0], car.box.yaw) > 170.0);
  }
}

TEST_CASE("Tracker: a motorcycle waiting end-on in a lane is no pedestrian", "[track][tracker][class]") {
  // Waiting at the junction, pointing at the pole down a lane that runs
  // along the line of sight: only its 0.8 m front shows, about a
  // pedestrian's footprint. Standing in that lane its length is a lower
  // bound (as when riding along the line of sight), without the speed rule.
  const auto last_class = [](bool with_lane) {
    Run r;
    if (with_lane) r.trk.lanes = {lane(0.0, 40.0, -1.75, 1.75, 180.0)};
    Target moto;
    moto.box = {20.0, 0.0, kPi, 2.2, 0.8, 1.4};
    run(r, {moto}, 40, 15);
    REQUIRE(r.frames.back().objects.size() == 1);
    return r.frames.back().objects[0].object_class;
  };
  CHECK(last_class(true) == rt::ObjectClass::kMotorcycle);
  // Control: without the lane the short front reads as a pedestrian.
  CHECK(last_class(false) == rt::ObjectClass::kPedestrian);
  SECTION("a pedestrian standing in that lane stays a pedestrian") {
    Run r;
    r.trk.lanes = {lane(0.0, 40.0, -1.75, 1.75, 180.0)};
    Target person;
    person.box = {20.0, 0.0, 0.0, 0.5, 0.5, 1.7};
    person.person = true;
    run(r, {person}, 40, 16);
    REQUIRE(r.frames.back().objects.size() == 1);
    CHECK(r.frames.back().objects[0].object_class == rt::ObjectClass::kPedestrian);
  }
}

TEST_CASE("Tracker: a box seen end-on is born along its lane", "[track][tracker][heading]") {
  // Only the rear face (1.8 m wide, 0.4 m deep) of a car waiting in a lane
  // going +y: the fit says l = 1.8 along x; the lane says the car points +y.
  Run r;
  r.trk.lanes = {lane(10.0, 13.5, -30.0, -4.0, 90.0)};
  Target rear;
  rear.box = {11.75, -12.0, 0.0, 1.8, 0.4, 1.5};
  run(r, {rear}, 3, 13);
  for (const auto& f : r.frames) {
    REQUIRE(f.objects.size() == 1);
    CHECK(heading_error_deg(f.objects[0], 0.5 * kPi) < 8.0);
  }
}

TEST_CASE("Tracker: motion overrides the lane: a wrong-way driver keeps the heading of its motion", "[track][tracker][heading]") {
  // Facing and moving -x at 6 m/s in a lane going +x, braking at 5 m/s^2
  // (piecewise, 1 m/s every 0.2 s) and standing still for 2 s. Once the
  // velocity has set the heading, the lane does not turn it back, and
  // neither does the filter's swing after the stop.
  Run r;
  r.trk.lanes = {lane(-10.0, 60.0, -3.5, 0.0, 0.0)};
  std::vector<Target> phases;
  double x = 35.0, t = 0.0;
  for (const double v : {6.0, 5.0, 4.0, 3.0, 2.0, 1.0, 0.0}) {
    const double len = v == 6.0 ? 2.0 : v == 0.0 ? 1e9 : 0.2;
    Target p;
    p.box = {x + v * t, -1.75, kPi, 4.5, 1.8, 1.5};  // at(p, t) = x
    p.vx = -v;
    p.t_on = t;
    p.t_off = t + len;
    phases.push_back(p);
    x -= v * len;
    t += len;
  }
  run(r, phases, 45, 14);
  for (std::size_t k = 10; k < r.frames.size(); ++k) {
    REQUIRE(r.frames[k].objects.size() == 1);
    INFO("frame " << k << " vx " << r.frames[k].objects[0].state[2]);
    CHECK(heading_error_deg(r.frames[k].objects[0], kPi) < 8.0);
  }
}

TEST_CASE("Tracker: a young track does not jump across its axis to the car in the next lane", "[track][tracker][association]") {
  // A car seen for two frames vanishes (it drove into a blind spot); in the
  // same frame a car appears 3 m to its side, inside the 4 m gate. A young
  // track's speed is unknown along its way, not across it.
  auto ids = [](double lateral_gate) {
    Run r;
    r.trk.young_lateral_gate = lateral_gate;
    Target a, b;
    a.box = {15.0, 0.0, 0.0, 4.5, 1.8, 1.5};
    a.t_off = 0.15;  // frames 0 and 1
    b.box = {15.0, 3.0, 0.0, 4.5, 1.8, 1.5};
    b.t_on = 0.15;
    run(r, {a, b}, 5, 16);
    REQUIRE(r.frames[1].objects.size() == 1);
    const std::uint32_t first = r.frames[1].objects[0].id;
    const auto* on_b = nearest(r.frames[4], 15.0, 3.0);
    REQUIRE(on_b != nullptr);
    return std::make_pair(first, on_b->id);
  };
  const auto gated = ids(1.5);
  CHECK(gated.first != gated.second);  // the car in the next lane is a track of its own
  SECTION("control: without the lateral gate the young track jumps to it") {
    const auto open = ids(0.0);
    CHECK(open.first == open.second);
  }
}

TEST_CASE("Tracker: a car arriving where a pedestrian stood does not take the pedestrian's track",
          "[track][tracker][association]") {
  // A person stands at (15, 0) for 2 s, then is gone (hidden); in that frame
  // a car crossing the view comes into it 1 m away, inside the gate. A
  // pedestrian's track cannot hold a 4.5 m box: the car is a track of its
  // own, and a car.
  auto run_case = [](double class_gate_sigma, bool& car_class) {
    Run r;
    r.trk.class_gate_sigma = class_gate_sigma;
    Target person, car;
    person.box = {15.0, 0.0, 0.0, 0.5, 0.5, 1.7};
    person.person = true;
    person.t_off = 2.0;
    car.box = {16.0, -11.0, kPi / 2, 4.5, 1.8, 1.5};
    car.vy = 5.0;
    car.t_on = 2.0;
    run(r, {person, car}, 30, 21);
    REQUIRE(r.frames[19].objects.size() == 1);
    REQUIRE(r.frames[19].objects[0].object_class == rt::ObjectClass::kPedestrian);
    const std::uint32_t pedestrian = r.frames[19].objects[0].id;
    const auto* on_car = nearest(r.frames[29], 16.0, -11.0 + 5.0 * 2.9, 3.0);
    REQUIRE(on_car != nullptr);
    car_class = on_car->object_class == rt::ObjectClass::kCar;
    return std::make_pair(pedestrian, on_car->id);
  };
  bool car_class = false;
  const auto gated = run_case(3.0, car_class);
  CHECK(gated.first != gated.second);
  CHECK(car_class);
  SECTION("control: without the class gate the car takes the pedestrian's track") {
    bool control_class = false;
    const auto open = run_case(0.0, control_class);
    CHECK(open.first == open.second);
  }
}

TEST_CASE("Tracker: two close crossing tracks keep their identities", "[track][tracker][association]") {
  // Two pedestrians in an X, passing with 1.0 m between their centres, and
  // two cars passing each other head-on in neighbouring lanes.
  SECTION("pedestrians") {
    Run r;
    Target a, b;
    a.person = b.person = true;
    a.box = {9.0, -3.0, 0, 0.5, 0.5, 1.7};
    a.vx = 1.0, a.vy = 1.0;
    b.box = {10.0, 3.0, 0, 0.5, 0.5, 1.7};
    b.vx = 1.0, b.vy = -1.0;  // at t = 3 s: a at (12, 0), b at (13, 0)
    run(r, {a, b}, 60, 5);
    keeps_identities(r, a, b, 3, 0.45);
  }
  SECTION("cars") {
    Run r;
    Target a, b;
    a.box = {4.0, -1.2, 0.0, 4.5, 1.8, 1.5};
    a.vx = 8.0;
    b.box = {28.0, 1.2, kPi, 4.5, 1.8, 1.5};  // 2.4 m between lane centres
    b.vx = -8.0;
    run(r, {a, b}, 30, 6);
    keeps_identities(r, a, b, 0, 1.0);
  }
}

TEST_CASE("Tracker: time going backwards or jumping resets, a repeated stamp does not predict", "[track][tracker][time]") {
  rt::test::TrackerRig rig(1);
  auto& [tracker, rng, pc, out, st] = rig;
  rt::test::add_box(pc, {12.0, 0.0, 0.0, 4.5, 1.8, 1.5}, rng);
  const std::int64_t t0 = 1'000'000'000'000;
  for (int k = 0; k < 5; ++k) tracker.step(pc, t0 + k * kFrameNs, out, st);
  REQUIRE(out.objects.size() == 1);
  const auto id = out.objects[0].id;
  tracker.step(pc, t0 + 4 * kFrameNs, out, st);  // same stamp again
  CHECK(st.time_resets == 0);
  REQUIRE(out.objects.size() == 1);
  CHECK(out.objects[0].id == id);
  tracker.step(pc, t0 + 2 * kFrameNs, out, st);  // backwards
  CHECK(st.time_resets == 1);
  REQUIRE(out.objects.size() == 1);
  CHECK(out.objects[0].id != id);  // a new track: the old ones were dropped
  CHECK(out.objects[0].age_frames == 1);
  for (double v : out.objects[0].state) CHECK(std::isfinite(v));
  const auto id2 = out.objects[0].id;
  tracker.step(pc, t0 + 2 * kFrameNs + 5'000'000'000LL, out, st);  // +5 s > max_dt
  CHECK(st.time_resets == 1);
  REQUIRE(out.objects.size() == 1);
  CHECK(out.objects[0].id != id2);
  tracker.reset();
  tracker.step(PointCloud{}, t0, out, st);
  CHECK(out.objects.empty());
}

TEST_CASE("Tracker: deletion times from the static map, no births in occluded areas", "[track][tracker][map]") {
  rt::MapArea vis;
  vis.vertices = {{0.0, -15.0}, {30.0, -15.0}, {30.0, 15.0}, {0.0, 15.0}};
  rt::MapArea occ;
  occ.kind = rt::MapArea::Kind::kOccluded;
  occ.vertices = {{18.0, -15.0}, {26.0, -15.0}, {26.0, -5.0}, {18.0, -5.0}};
  // How long a track survives its last detection, per zone.
  auto survival = [&](double x, double y) {
    Run r;
    r.trk.areas = {vis, occ};
    Target car;
    car.box = {x, y, 0.0, 4.5, 1.8, 1.5};
    car.t_off = 1.0;
    run(r, {car}, 40);
    int last = -1;
    for (std::size_t k = 0; k < r.frames.size(); ++k) {
      if (!r.frames[k].objects.empty()) last = static_cast<int>(k);
    }
    return (last - 9) * 0.1;  // the last detection is frame 9
  };
  CHECK(survival(10.0, 0.0) == Approx(1.0).margin(0.01));
  CHECK(survival(28.0, 12.0) == Approx(1.0).margin(0.01));  // partly outside the map: its centre is inside
  // Outside the map (the visible polygon clipped to x < 20): t_delete = 0.
  vis.vertices = {{0.0, -15.0}, {20.0, -15.0}, {20.0, 15.0}, {0.0, 15.0}};
  CHECK(survival(25.0, 5.0) == Approx(0.0).margin(0.01));
  // Occluded: a track that enters the occluded area survives 2 s there ...
  Run r;
  r.trk.areas = {vis, occ};
  Target car;
  car.box = {15.0, -8.0, 0.0, 4.5, 1.8, 1.5};
  car.vx = 2.0;
  car.t_off = 2.0;  // last seen at x = 18.8 (frame 19), inside the occluded polygon, which it does not leave
  run(r, {car}, 50);
  int last = -1;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    if (!r.frames[k].objects.empty()) last = static_cast<int>(k);
  }
  CHECK((last - 19) * 0.1 == Approx(2.0).margin(0.01));
  // ... and an object that first appears inside it is never born.
  Run r2;
  r2.trk.areas = {vis, occ};
  Target hidden;
  hidden.box = {22.0, -10.0, 0.0, 4.5, 1.8, 1.5};
  run(r2, {hidden}, 10);
  for (std::size_t k = 0; k < r2.frames.size(); ++k) {
    CHECK(r2.frames[k].objects.empty());
    CHECK(r2.stats[k].births_refused == 1);
  }
}

TEST_CASE("Tracker: a flickering cluster stays below 0.35 existence, a steady one above 0.5", "[track][tracker][existence]") {
  rt::test::TrackerRig rig(8);
  auto& [tracker, rng, pc, out, st] = rig;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double max_bush = 0.0, min_car = 1.0, sum_bush = 0.0;
  int n_bush = 0;
  for (int k = 0; k < 80; ++k) {
    pc.clear();
    // A steady parked car, and a bush in the wind: seen in one frame of three,
    // with a random shape each time.
    rt::test::add_box(pc, {10.0, -5.0, 0.2, 4.5, 1.8, 1.5}, rng);
    if (k % 3 == 0) {
      rt::test::add_box(
          pc, {15.0 + 0.3 * u(rng), 6.0 + 0.3 * u(rng), u(rng) * kPi, 0.8 + 1.5 * u(rng), 0.6 + 0.8 * u(rng), 0.8 + 0.6 * u(rng)},
          rng);
    }
    tracker.step(pc, 5'000'000'000LL + k * kFrameNs, out, st);
    for (const auto& o : out.objects) {
      if (std::hypot(o.state[0] - 10.0, o.state[1] + 5.0) < 1.0) {
        if (k >= 10) min_car = std::min(min_car, o.existence);
      } else if (o.age_frames >= 10) {  // after the bush track's first second
        max_bush = std::max(max_bush, o.existence);
        sum_bush += o.existence;
        ++n_bush;
      }
    }
  }
  REQUIRE(n_bush > 30);
  INFO("car min " << min_car << ", bush mean " << sum_bush / n_bush << " max " << max_bush);
  CHECK(min_car > 0.5);
  CHECK(sum_bush / n_bush < 0.35);
  CHECK(max_bush < 0.45);
}

TEST_CASE("Tracker: a cyclist turning toward the sensor stays a cyclist", "[track][tracker][class]") {
  // Seen from the side for 2 s, then riding straight at the sensor, where
  // only its 0.6 m front is visible (the paper's one misclassification).
  rt::test::TrackerRig rig(9);
  auto& [tracker, rng, pc, out, st] = rig;
  int wrong = 0, frames = 0;
  double x = 20.0, y = -8.0, yaw = 0.5 * kPi;
  const double v = 5.0;  // 18 km/h
  for (int k = 0; k < 60; ++k) {
    pc.clear();
    if (k >= 20) {  // turn toward the sensor at 60 deg/s, then ride straight at it
      const double want = std::atan2(-y, -x);
      const double e = std::remainder(want - yaw, 2.0 * kPi);
      yaw += std::clamp(e, -0.1047, 0.1047);
    }
    rt::test::add_box(pc, {x, y, yaw, 1.8, 0.6, 1.7}, rng);
    tracker.step(pc, 9'000'000'000LL + k * kFrameNs, out, st);
    x += v * 0.1 * std::cos(yaw);
    y += v * 0.1 * std::sin(yaw);
    if (k >= 15 && out.objects.size() == 1) {
      ++frames;
      INFO("frame " << k);
      CHECK(out.objects[0].object_class == rt::ObjectClass::kCyclist);
      wrong += out.objects[0].object_class != rt::ObjectClass::kCyclist ? 1 : 0;
    }
  }
  CHECK(frames == 45);
  CHECK(wrong == 0);
}
