// Existence from evidence and confirmation (tracking.evidence_*,
// confirm_existence, publish_tentative): what a detection shows decides how
// soon a track is confirmed; only confirmed tracks are published by default.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "track/existence.hpp"
#include "track/observer_scene.hpp"
#include "track/tracker.hpp"

namespace {
constexpr std::int64_t kT0 = 1'700'000'000'000'000'000;
constexpr std::int64_t kFrameNs = 100'000'000;  // 10 Hz

struct Frame {
  std::size_t published = 0;
  bool confirmed = false;  // the first published object's flag
  double existence = 0.0;  // the first published object's
  std::uint32_t tracks = 0, confirmed_tracks = 0;
};

// n frames of one scene drawn by `draw(k, pc, rng)`; what each frame published.
template <class Draw> std::vector<Frame> run(const rt::TrackingConfig& tc, int n, Draw draw) {
  rt::Tracker tracker({}, tc, 20000);
  rt::PointCloud pc;
  rt::ObjectList out;
  rt::TrackerStats st;
  std::mt19937 rng(11);
  std::vector<Frame> frames;
  for (int k = 0; k < n; ++k) {
    pc.clear();
    draw(k, pc, rng);
    tracker.step(pc, kT0 + k * kFrameNs, out, st);
    Frame f;
    f.published = out.objects.size();
    if (!out.objects.empty()) {
      f.confirmed = out.objects[0].confirmed;
      f.existence = out.objects[0].existence;
    }
    f.tracks = st.tracks;
    f.confirmed_tracks = st.confirmed;
    frames.push_back(f);
  }
  return frames;
}

int first_published(const std::vector<Frame>& frames) {
  for (std::size_t k = 0; k < frames.size(); ++k)
    if (frames[k].published > 0) return static_cast<int>(k);
  return -1;
}

// A car driving away at 10 m/s from 12 m, its near faces every 0.25 m: about 150 returns.
void car(int k, rt::PointCloud& pc, std::mt19937& rng) {
  rt::test::add_box(pc, {12.0 + 1.0 * k, 3.0, 0.0, 4.5, 1.8, 1.5}, rng, 0.25);
}
}  // namespace

TEST_CASE("Existence from evidence: returns and a road user's size, nothing below the minimum", "[track][existence]") {
  const rt::TrackingConfig cfg;
  const auto lo = static_cast<std::uint32_t>(cfg.evidence_min_points), hi = static_cast<std::uint32_t>(cfg.evidence_full_points);
  REQUIRE(lo >= 2);
  REQUIRE(hi > lo + 1);
  CHECK(rt::detection_evidence(cfg, lo / 2, 1.0) == 0.0);
  CHECK(rt::detection_evidence(cfg, lo, 1.0) == 0.0);
  CHECK(rt::detection_evidence(cfg, (lo + hi) / 2, 1.0) ==
        Approx((0.5 * (lo + hi) - lo) / (hi - lo) * cfg.evidence_gain).epsilon(0.05));
  CHECK(rt::detection_evidence(cfg, hi, 1.0) == Approx(cfg.evidence_gain));
  CHECK(rt::detection_evidence(cfg, 5000, 1.0) == Approx(cfg.evidence_gain));
  CHECK(rt::detection_evidence(cfg, 5000, 0.0) == 0.0);
  CHECK(rt::logistic(rt::logit(0.3)) == Approx(0.3));
}

TEST_CASE("Confirmation: a car with 150 returns is confirmed and published in its second frame", "[track][existence]") {
  const rt::TrackingConfig tc;  // defaults: only confirmed tracks are published, from the second association
  const auto frames = run(tc, 8, car);
  REQUIRE(first_published(frames) == 1);
  CHECK(frames[1].confirmed);
  CHECK(frames[1].existence >= tc.confirm_existence);
  CHECK(frames[1].confirmed_tracks == 1);
  SECTION("control: the paper's existence alone confirms it three frames later") {
    rt::TrackingConfig paper = tc;
    paper.evidence_existence = false;
    const auto late = run(paper, 8, car);
    INFO("first published at frame " << first_published(late));
    CHECK(first_published(late) >= 4);
  }
}

TEST_CASE("Confirmation: a sparse object waits for its history, a tentative one is published only on request",
          "[track][existence]") {
  // A pedestrian walking at 1.2 m/s with 16 returns (a far one): little
  // evidence per frame (tracking.evidence_min_points .. evidence_full_points).
  auto person = [](int k, rt::PointCloud& pc, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-0.01, 0.01);
    const double x = 8.0 + 0.12 * k, y = -2.0, toward = std::atan2(-y, -x);
    for (int a = 0; a < 2; ++a)
      for (int z = 0; z < 8; ++z)
        pc.push_back(static_cast<float>(x + 0.25 * std::cos(toward + 0.6 * (a - 2)) + u(rng)),
                     static_cast<float>(y + 0.25 * std::sin(toward + 0.6 * (a - 2)) + u(rng)), static_cast<float>(0.3 + 0.2 * z));
  };
  rt::TrackingConfig tc;
  const auto quiet = run(tc, 12, person);
  const int first = first_published(quiet);
  INFO("first published at frame " << first);
  CHECK(first >= 2);
  tc.publish_tentative = true;
  const auto all = run(tc, 12, person);
  REQUIRE(first_published(all) == 1);  // the second association, tentative
  CHECK_FALSE(all[1].confirmed);
  CHECK(all[1].confirmed_tracks == 0);
  CHECK(all[1].tracks == 1);
}

TEST_CASE("Existence from evidence: a fence's returns add nothing, a confirmed track stays confirmed while it coasts",
          "[track][existence]") {
  rt::TrackingConfig tc;
  tc.publish_tentative = true;
  // A fence section 6 m long, 0.15 m thick, 1.2 m high, with some 300 returns.
  auto fence = [](int, rt::PointCloud& pc, std::mt19937& rng) {
    rt::test::add_box(pc, {15.0, -6.0, 0.0, 6.0, 0.15, 1.2}, rng, 0.1);
  };
  const auto with = run(tc, 6, fence);
  rt::TrackingConfig paper = tc;
  paper.evidence_existence = false;
  const auto without = run(paper, 6, fence);
  REQUIRE(with.size() == without.size());
  for (std::size_t k = 1; k < with.size(); ++k) {
    INFO("frame " << k);
    REQUIRE(with[k].published == 1);
    CHECK(with[k].existence == Approx(without[k].existence).margin(0.02));
  }
  // The car of the test above, hidden from frame 4 on: still published, confirmed, while it coasts.
  auto hidden = [](int k, rt::PointCloud& pc, std::mt19937& rng) {
    if (k < 4) car(k, pc, rng);
  };
  const auto coast = run(rt::TrackingConfig{}, 9, hidden);
  for (int k = 4; k < 9; ++k) {
    INFO("frame " << k);
    REQUIRE(coast[static_cast<std::size_t>(k)].published == 1);
    CHECK(coast[static_cast<std::size_t>(k)].confirmed);
  }
}
