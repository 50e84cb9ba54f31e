// The evaluator's metrics pinned by small hand-computed sequences:
// CLEAR-MOT (Bernardin & Stiefelhagen 2008) and HOTA (Luiten et al. 2021).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/polygon.hpp"
#include "eval/metrics.hpp"

using namespace rt::eval;

namespace {
TruthObject gt(std::int64_t id, double x, double y, rt::ObjectClass c = rt::ObjectClass::kCar, int hits = 50, double yaw = 0) {
  TruthObject o;
  o.id = id;
  o.x = x;
  o.y = y;
  o.cls = c;
  o.hits = hits;
  o.yaw = yaw;
  o.l = 4.5;
  o.w = 1.8;
  o.h = 1.5;
  return o;
}
TrackObject tr(std::int64_t id, double x, double y, rt::ObjectClass c = rt::ObjectClass::kCar, double ex = 0.5, double yaw = 0) {
  TrackObject o;
  o.id = id;
  o.x = x;
  o.y = y;
  o.cls = c;
  o.existence = ex;
  o.yaw = yaw;
  o.l = 4.5;
  o.w = 1.8;
  o.h = 1.5;
  return o;
}
EvalFrame frame(double t, std::vector<TruthObject> g, std::vector<TrackObject> k) {
  EvalFrame f;
  f.stamp = t;
  f.gt = std::move(g);
  f.trk = std::move(k);
  return f;
}

// Two objects, A (id 1) and B (id 2), five frames; see the comments per frame.
std::vector<EvalFrame> clear_sequence() {
  return {
      // 0: A-10 at 0.5 m, B-11 at 1.0 m.
      frame(0.0, {gt(1, 0, 0), gt(2, 10, 0)}, {tr(10, 0.5, 0), tr(11, 10, 1)}),
      // 1: A-10 at 0.3 m; 11 is 3 m from B (beyond the gate): FN + FP.
      frame(0.1, {gt(1, 1, 0), gt(2, 11, 0)}, {tr(10, 1, 0.3), tr(11, 14, 0)}),
      // 2: the ids cross: A-12 (0.2 m), B-10 (0.4 m): two ID switches.
      frame(0.2, {gt(1, 2, 0), gt(2, 12, 0)}, {tr(12, 2.2, 0), tr(10, 12, 0.4)}),
      // 3: exact matches and one far false positive.
      frame(0.3, {gt(1, 3, 0), gt(2, 13, 0)}, {tr(12, 3, 0), tr(10, 13, 0), tr(13, 50, 50)}),
      // 4: B gone. A keeps its track 12 (1.9 m, inside the gate) although 14 is
      //    closer (0.1 m): B&S keep valid correspondences, so 14 is an FP and no switch.
      frame(0.4, {gt(1, 4, 0)}, {tr(12, 4, 1.9), tr(14, 4, 0.1)}),
  };
}
}  // namespace

TEST_CASE("assignment: optimal, rectangular, forbidden pairs, most pairs first", "[eval][assign]") {
  // Optimum 1 + 2 + 2 = 5: rows -> columns 1, 0, 2.
  const auto a = assign_min_cost({4, 1, 3, 2, 0, 5, 3, 2, 2}, 3, 3, 1e9);
  CHECK(a == std::vector<int>{1, 0, 2});
  // 2 x 3 and 3 x 2.
  CHECK(assign_min_cost({5, 1, 9, 2, 8, 1}, 2, 3, 1e9) == std::vector<int>{1, 2});
  CHECK(assign_min_cost({5, 2, 1, 8, 9, 1}, 3, 2, 1e9) == std::vector<int>{-1, 0, 1});  // 1 + 1 beats 2 + 1
  // Forbidden pairs stay unassigned.
  CHECK(assign_min_cost({1, 1e9, 1e9, 1e9}, 2, 2, 1e9) == std::vector<int>{0, -1});
  // Two allowed pairs (2 + 0.5) beat one cheaper pair (1).
  CHECK(assign_min_cost({1, 2, 0.5, 1e9}, 2, 2, 1e9) == std::vector<int>{1, 0});
  CHECK(assign_min_cost({}, 0, 3, 1e9).empty());
}

TEST_CASE("CLEAR-MOT: hand-computed sequence", "[eval][clear]") {
  const auto frames = clear_sequence();
  FrameMatches m;
  const auto c = clear_mot(frames, EvalOptions{}, &m);
  CHECK(c.gt == 9);
  CHECK(c.tp == 8);
  CHECK(c.fn == 1);
  CHECK(c.fp == 3);
  CHECK(c.idsw == 2);
  CHECK(c.mota == Approx(1.0 - 6.0 / 9.0));
  CHECK(c.motp == Approx((0.5 + 1.0 + 0.3 + 0.2 + 0.4 + 0 + 0 + 1.9) / 8.0));
  CHECK(c.frag == 1);  // B: matched, lost, matched again
  CHECK(c.gt_ids == 2);
  CHECK(c.mostly_tracked == 1);     // A 5/5
  CHECK(c.partially_tracked == 1);  // B 3/4
  CHECK(c.mostly_lost == 0);
  CHECK(c.track_ids == 5);
  REQUIRE(m.size() == 5);
  REQUIRE(m[4].size() == 1);
  CHECK(frames[4].trk[static_cast<std::size_t>(m[4][0].trk)].id == 12);
}

TEST_CASE("CLEAR-MOT: a gate of 0.35 m changes the counts as defined", "[eval][clear]") {
  EvalOptions o;
  o.gate_m = 0.35;
  const auto c = clear_mot(clear_sequence(), o);
  // Matches within 0.35 m: f1 A-10 (0.3), f2 A-12 (0.2), f3 both (0), f4 A-14 (0.1; 12 is now beyond).
  CHECK(c.tp == 5);
  CHECK(c.fn == 4);
  CHECK(c.fp == 11 - 5);
  CHECK(c.idsw == 2);  // A: 10 -> 12 (f2), 12 -> 14 (f4)
  CHECK(c.mota == Approx(1.0 - (4.0 + 6.0 + 2.0) / 9.0));
}

TEST_CASE("HOTA: perfect, an ID switch halves AssA, distance sets the alphas that match", "[eval][hota]") {
  const EvalOptions o;
  {
    std::vector<EvalFrame> f;
    for (int k = 0; k < 4; ++k) f.push_back(frame(0.1 * k, {gt(1, k, 0)}, {tr(7, k, 0)}));
    const auto h = hota(f, o);
    CHECK(h.hota == Approx(1.0));
    CHECK(h.deta == Approx(1.0));
    CHECK(h.assa == Approx(1.0));
    CHECK(h.loca == Approx(1.0));
    CHECK(h.alpha.size() == 19);
  }
  {
    // Track 1 for two frames, track 2 for two: A(c) = TPA / (TPA + FNA + FPA) = 2 / (2 + 2 + 0).
    std::vector<EvalFrame> f;
    for (int k = 0; k < 4; ++k) f.push_back(frame(0.1 * k, {gt(1, k, 0)}, {tr(k < 2 ? 1 : 2, k, 0)}));
    const auto h = hota(f, o);
    CHECK(h.deta == Approx(1.0));
    CHECK(h.assa == Approx(0.5));
    CHECK(h.hota == Approx(std::sqrt(0.5)));
  }
  {
    // Always 0.9 m off: S = 1 - 0.9 / 2 = 0.55, a TP for alpha = 0.05 .. 0.55 (11 of 19).
    std::vector<EvalFrame> f;
    for (int k = 0; k < 3; ++k) f.push_back(frame(0.1 * k, {gt(1, k, 0)}, {tr(3, k + 0.9, 0)}));
    const auto h = hota(f, o);
    CHECK(h.hota == Approx(11.0 / 19.0));
    CHECK(h.deta == Approx(11.0 / 19.0));
    CHECK(h.assa == Approx(11.0 / 19.0));
    CHECK(h.loca == Approx(0.55));  // over the alphas with true positives
    CHECK(h.hota_a[10] == Approx(1.0));
    CHECK(h.hota_a[11] == Approx(0.0));
  }
  {
    // Detection errors: 2 truth, 1 track per frame, plus a false track in one of two frames.
    // TP 2, FN 2, FP 1 at every alpha (S = 1): DetA = 2 / 5; AssA = 1 (A-1 always).
    std::vector<EvalFrame> f = {frame(0.0, {gt(1, 0, 0), gt(2, 10, 0)}, {tr(1, 0, 0)}),
                                frame(0.1, {gt(1, 1, 0), gt(2, 11, 0)}, {tr(1, 1, 0), tr(9, 30, 0)})};
    const auto h = hota(f, o);
    CHECK(h.deta == Approx(0.4));
    CHECK(h.assa == Approx(1.0));
    CHECK(h.hota == Approx(std::sqrt(0.4)));
  }
}

TEST_CASE("deviations: forward/lateral in the truth's heading, wrapped yaw, RMSEs", "[eval][errors]") {
  auto g = gt(1, 10, 5, rt::ObjectClass::kCar, 50, M_PI / 2);  // heading +y
  auto t = tr(4, 10.3, 5.5, rt::ObjectClass::kCar, 0.5, M_PI / 2 + 10 * M_PI / 180);
  t.l = 4.0;
  t.w = 2.0;
  auto g2 = gt(2, 0, 0, rt::ObjectClass::kCar, 50, 179 * M_PI / 180);
  auto t2 = tr(5, 0, 0, rt::ObjectClass::kCar, 0.5, -179 * M_PI / 180);
  auto p = gt(3, 20, 0, rt::ObjectClass::kPedestrian);
  auto tp = tr(6, 20, 0, rt::ObjectClass::kPedestrian, 0.5, 1.0);
  const std::vector<EvalFrame> f = {frame(0, {g, g2, p}, {t, t2, tp})};
  FrameMatches m;
  clear_mot(f, EvalOptions{}, &m);
  const auto d = deviations(f, m);
  REQUIRE(d.forward.size() == 3);
  CHECK(d.forward[0] == Approx(0.5));
  CHECK(d.lateral[0] == Approx(-0.3));
  REQUIRE(d.orientation_deg.size() == 2);  // the pedestrian has no heading
  CHECK(d.orientation_deg[0] == Approx(10.0));
  CHECK(d.orientation_deg[1] == Approx(2.0));
  CHECK(d.orientation_rmse_deg == Approx(std::sqrt((100.0 + 4.0) / 2)));
  CHECK(d.pose_rmse == Approx(std::sqrt((0.34 + 0 + 0) / 3)));
  CHECK(d.length_rmse == Approx(std::sqrt(0.25 / 3)));
  CHECK(d.dimension_rmse == Approx(std::sqrt((0.25 + 0.04) / 9)));
}

TEST_CASE("deviations: vehicles that move and vehicles that never move (axis, facing the wrong way)", "[eval][errors]") {
  // A parked car (never moving) tracked facing the wrong way, 2 deg off its
  // axis, and a car that moves in the second frame, tracked 5 deg off.
  auto parked = gt(1, 10, 5, rt::ObjectClass::kCar, 50, 0.0);
  auto wrong_way = tr(4, 10, 5, rt::ObjectClass::kCar, 0.5, M_PI + 2 * M_PI / 180);
  auto mover = gt(2, 20, -5, rt::ObjectClass::kCar, 50, 0.0);
  auto mover_moving = mover;
  mover_moving.vx = 5.0;
  auto off = tr(5, 20, -5, rt::ObjectClass::kCar, 0.5, 5 * M_PI / 180);
  const std::vector<EvalFrame> f = {frame(0, {parked, mover}, {wrong_way, off}),
                                    frame(0.1, {parked, mover_moving}, {wrong_way, off})};
  FrameMatches m;
  clear_mot(f, EvalOptions{}, &m);
  const auto d = deviations(f, m);
  REQUIRE(d.orientation_vehicle_deg.size() == 4);
  REQUIRE(d.orientation_vehicle_moved_deg.size() == 2);  // both frames of the car that moves at some time
  CHECK(d.orientation_vehicle_moved_rmse_deg == Approx(5.0));
  REQUIRE(d.orientation_vehicle_unmoved_axis_deg.size() == 2);
  CHECK(d.orientation_vehicle_unmoved_axis_rmse_deg == Approx(2.0));  // the axis is right but for 2 deg
  CHECK(d.vehicle_unmoved_reversed_share == Approx(1.0));
  CHECK(d.orientation_vehicle_rmse_deg > 100.0);  // the direction error stays in the vehicles' figure
}

TEST_CASE("classes, existence, missed and broken objects", "[eval][classes]") {
  using C = rt::ObjectClass;
  std::vector<EvalFrame> f;
  // Track 10 follows car A: car, car, other -> majority car (correct).
  // Track 11 follows cyclist B: pedestrian twice -> wrong.
  // Track 99 is never near anything (a false track).
  f.push_back(frame(0.0, {gt(1, 0, 0, C::kCar), gt(2, 10, 0, C::kCyclist)},
                    {tr(10, 0, 0, C::kCar, 0.6), tr(11, 10, 0, C::kPedestrian, 0.9), tr(99, 30, 30, C::kOther, 0.2)}));
  f.push_back(frame(0.1, {gt(1, 1, 0, C::kCar), gt(2, 11, 0, C::kCyclist)},
                    {tr(10, 1, 0, C::kCar, 0.8), tr(11, 11, 0, C::kPedestrian, 0.9), tr(99, 30, 30, C::kOther, 0.4)}));
  f.push_back(frame(0.2, {gt(1, 2, 0, C::kCar)}, {tr(12, 2, 0, C::kOther, 0.1)}));
  const EvalOptions o;
  FrameMatches m;
  clear_mot(f, o, &m);
  const auto c = classes(f, m);
  CHECK(c.tracks == 3);  // 10, 11, 12
  CHECK(c.correct == 1);
  CHECK(c.accuracy == Approx(1.0 / 3.0));
  CHECK(c.frame_accuracy == Approx(2.0 / 5.0));
  CHECK(c.confusion[static_cast<std::size_t>(C::kCyclist)][static_cast<std::size_t>(C::kPedestrian)] == 1);
  CHECK(c.confusion[static_cast<std::size_t>(C::kCar)][static_cast<std::size_t>(C::kCar)] == 1);
  CHECK(c.confusion[static_cast<std::size_t>(C::kCar)][static_cast<std::size_t>(C::kOther)] == 1);
  const auto e = existence(f, m, o);
  CHECK(e.true_tracks == 3);
  CHECK(e.false_tracks == 1);
  CHECK(e.mean_false == Approx(0.3));
  CHECK(e.mean_true == Approx((0.7 + 0.9 + 0.1) / 3));
  const auto ids = id_stats(f, m, o, 0.1);
  CHECK(ids.broken == 1);  // A: tracks 10 and 12
  CHECK(ids.missed_objects == 0);
  // An object visible (>= 20 hits) for 12 frames (1.2 s) and never matched is missed;
  // one visible for 0.5 s is not counted.
  std::vector<EvalFrame> g;
  for (int k = 0; k < 12; ++k) g.push_back(frame(0.1 * k, {gt(5, 0, 0, C::kCar, 25), gt(6, 9, 9, C::kCar, k < 5 ? 25 : 3)}, {}));
  FrameMatches mg;
  clear_mot(g, o, &mg);
  const auto idg = id_stats(g, mg, o, 0.1);
  CHECK(idg.missed_objects == 1);
  REQUIRE(idg.missed_ids.size() == 1);
  CHECK(idg.missed_ids[0] == 5);
}

TEST_CASE("latency percentiles and deadline shares", "[eval][latency]") {
  std::vector<TrackFrame> t(100);
  for (int i = 0; i < 100; ++i) t[static_cast<std::size_t>(i)].latency_ms = i + 1.0;
  t.push_back(TrackFrame{});  // no latency: not counted
  const auto l = latency(t);
  CHECK(l.frames == 100);
  CHECK(l.mean == Approx(50.5));
  CHECK(l.p50 == Approx(50.5));
  CHECK(l.p95 == Approx(95.05));
  CHECK(l.max == 100.0);
  CHECK(l.under_50 == Approx(0.49));
  CHECK(l.under_100 == Approx(0.99));
  CHECK(std::isnan(latency({}).mean));
}

TEST_CASE("align_frames: nearest stamp within half a period, recording span, ignored truth", "[eval][align]") {
  std::vector<TruthFrame> truth(5);
  for (int k = 0; k < 5; ++k) {
    truth[static_cast<std::size_t>(k)].stamp = 100.0 + 0.1 * k;
    truth[static_cast<std::size_t>(k)].objects = {gt(1, k, 0), gt(2, 20, 5, rt::ObjectClass::kCar, 0)};  // 2 is unobservable
  }
  std::vector<TrackFrame> tracks(3);
  tracks[0].stamp = 100.11;
  tracks[0].objects = {tr(1, 1, 0), tr(2, 20, 5)};  // a track on the unobservable object: neither TP nor FP
  tracks[1].stamp = 100.37;                         // nearest truth 100.4, 0.03 s off: paired
  tracks[1].objects = {tr(1, 4, 0)};
  tracks[2].stamp = 100.40;
  tracks[2].objects = {tr(1, 4, 0)};
  const auto f = align_frames(truth, tracks, EvalOptions{});
  REQUIRE(f.size() == 4);  // 100.1 .. 100.4 lie in the recording's span
  CHECK(f[0].stamp == Approx(100.1));
  CHECK(f[0].trk.size() == 1);
  CHECK(f[0].gt.size() == 1);
  CHECK_FALSE(f[1].has_tracks);  // 100.2: no recorded frame within 0.05 s
  CHECK(f[2].has_tracks == false);
  CHECK(f[3].has_tracks);
  const auto c = clear_mot(f, EvalOptions{});
  CHECK(c.fp == 0);
  CHECK(c.fn == 2);
  CHECK(c.tp == 2);
}

TEST_CASE("confirmation: frames to the first confirmed match, MOTA over confirmed tracks, confirmed false tracks",
          "[eval][existence]") {
  using C = rt::ObjectClass;
  std::vector<EvalFrame> f;
  // Car 1 (50 returns from frame 0) is tracked by 10, confirmed from frame 2:
  // 3 frames, both counted. Car 2 has 5 returns in frame 0 and 30 from frame 1;
  // track 20 is confirmed by its recorded flag in frame 1 although its
  // existence is 0.3: 1 frame. Track 99 matches nothing and reaches 0.6 in frame 3.
  for (int k = 0; k < 4; ++k) {
    auto t10 = tr(10, k, 0, C::kCar, k >= 2 ? 0.7 : 0.3);
    auto t20 = tr(20, 10 + k, 0, C::kCar, 0.3);
    t20.confirmed = k >= 1 ? 1 : 0;
    f.push_back(frame(0.1 * k, {gt(1, k, 0), gt(2, 10 + k, 0, C::kCar, k == 0 ? 5 : 30)},
                      {t10, t20, tr(99, 40, 40, C::kOther, k == 3 ? 0.6 : 0.2)}));
  }
  const EvalOptions o;
  FrameMatches m;
  const auto all = clear_mot(f, o, &m);
  const auto c = confirmation(f, m, o);
  CHECK(c.objects == 2);
  CHECK(c.confirmed == 2);
  REQUIRE(c.frames.size() == 2);
  CHECK(c.frames == std::vector<double>{3, 1});
  CHECK(c.median == Approx(2.0));
  const auto conf = clear_mot(confirmed_only(f, o), o);
  CHECK(all.fp == 4);   // track 99 in every frame
  CHECK(conf.fp == 1);  // track 99 in frame 3 only
  CHECK(conf.fn == 3);  // car 1 in frames 0 and 1, car 2 in frame 0
  const auto e = existence(f, m, o);
  CHECK(e.false_tracks == 1);
  CHECK(e.false_confirmed == 1);
}

TEST_CASE("BEV IoU of rectangles: identical, shifted, rotated, apart", "[eval][overlap]") {
  const auto a = rt::rectangle(0, 0, 4, 2, 0);
  CHECK(rt::rectangle_iou(a, a) == Approx(1.0));
  // Shifted by 2 m along its length: 2 x 2 shared of 8 + 8 - 4.
  CHECK(rt::rectangle_iou(a, rt::rectangle(2, 0, 4, 2, 0)) == Approx(4.0 / 12.0));
  // A 2 x 2 square turned 45 deg in a 2 x 2 square, same centre: the shared
  // octagon is 8 (sqrt 2 - 1) of 4 + 4 - that.
  const double oct = 8.0 * (std::sqrt(2.0) - 1.0);
  CHECK(rt::rectangle_iou(rt::rectangle(0, 0, 2, 2, 0), rt::rectangle(0, 0, 2, 2, 0.25 * M_PI)) == Approx(oct / (8.0 - oct)));
  // The same box facing the other way is the same footprint.
  CHECK(rt::rectangle_iou(a, rt::rectangle(0, 0, 4, 2, M_PI)) == Approx(1.0));
  CHECK(rt::rectangle_iou(a, rt::rectangle(10, 0, 4, 2, 0)) == 0.0);
  CHECK(rt::rectangle_iou(a, rt::rectangle(0, 0, 0, 2, 0)) == 0.0);
}

TEST_CASE("box overlap: vehicles in the range band, from their first confirmed frame", "[eval][overlap]") {
  EvalOptions opt;
  // A car 30 m out: frame 0 matched to a tentative track (not counted yet),
  // frame 1 confirmed and exact, frame 2 a box 3 m long at its rear end
  // (inside the car's 4.5 m: IoU 3 / 4.5), frame 3 one 2.4 m long (IoU
  // 0.533), frame 4 unmatched (not good).
  // A pedestrian in the band and a car at 50 m do not count.
  std::vector<EvalFrame> frames;
  auto short_box = [](double l, double x) {
    TrackObject o = tr(1, x, 0.0, rt::ObjectClass::kCar, 0.9);
    o.l = l;
    return o;
  };
  frames.push_back(frame(0.0, {gt(1, 30, 0), gt(2, 50, 0)},
                         {tr(1, 30, 0, rt::ObjectClass::kCar, 0.2), tr(2, 50, 0, rt::ObjectClass::kCar, 0.9)}));
  frames.push_back(
      frame(0.1, {gt(1, 30, 0), gt(3, 25, 5, rt::ObjectClass::kPedestrian)}, {tr(1, 30, 0, rt::ObjectClass::kCar, 0.9)}));
  frames.push_back(frame(0.2, {gt(1, 30, 0)}, {short_box(3.0, 29.25)}));
  frames.push_back(frame(0.3, {gt(1, 30, 0)}, {short_box(2.4, 28.95)}));
  frames.push_back(frame(0.4, {gt(1, 30, 0)}, {}));
  FrameMatches m;
  clear_mot(frames, opt, &m);
  const BoxOverlapStats b = box_overlap(frames, m, opt);
  CHECK(b.vehicles == 1);
  CHECK(b.frames == 4);
  CHECK(b.good == 3);
  CHECK(b.share == Approx(0.75));
  REQUIRE(b.iou.size() == 3);
  CHECK(b.iou[0] == Approx(1.0));
  CHECK(b.iou[1] == Approx(3.0 / 4.5));
  CHECK(b.iou[2] == Approx(2.4 / 4.5));
  // A stricter IoU drops the 2.4 m box.
  opt.overlap_iou = 0.6;
  CHECK(box_overlap(frames, m, opt).good == 2);
}
