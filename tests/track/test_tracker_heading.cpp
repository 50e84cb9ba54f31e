// The heading published for a road user on foot (tracking.walking_heading_speed):
// where its velocity points, kept while it stands.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "track/tracker.hpp"
#include "tracker_rig.hpp"

namespace {
constexpr double kPi = 3.14159265358979323846;

// A person at (x, y): the near half of a 0.5 m column, 40 returns.
void person(rt::PointCloud& pc, double x, double y, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  const double toward = std::atan2(-y, -x);
  for (int a = 0; a < 5; ++a)
    for (int z = 0; z < 8; ++z)
      pc.push_back(static_cast<float>(x + 0.25 * std::cos(toward + 0.6 * (a - 2)) + u(rng)),
                   static_cast<float>(y + 0.25 * std::sin(toward + 0.6 * (a - 2)) + u(rng)), static_cast<float>(0.3 + 0.2 * z));
}

// Walks along +y at 1.3 m/s for `walk` frames, then stands for `stand`
// frames; the published heading of each frame (NaN when nothing is published).
std::vector<double> headings(double walking_heading_speed, int walk, int stand) {
  rt::TrackingConfig tc;
  tc.walking_heading_speed = walking_heading_speed;
  rt::test::TrackerRig r(3, tc);  // every track published from its birth
  std::vector<double> yaw;
  double y = -4.0;
  for (int k = 0; k < walk + stand; ++k) {
    if (k < walk && k > 0) y += 0.13;
    r.pc.clear();
    person(r.pc, 10.0, y, r.rng);
    r.tracker.step(r.pc, 1'700'000'000'000'000'000 + k * 100'000'000LL, r.out, r.st);
    yaw.push_back(r.out.objects.size() == 1 ? r.out.objects[0].state[4] : std::nan(""));
  }
  return yaw;
}

double off(double yaw, double ref) { return std::abs(std::remainder(yaw - ref, 2.0 * kPi)) * 180.0 / kPi; }
}  // namespace

TEST_CASE("a walking pedestrian is published heading where it walks, and keeps that heading while it stands",
          "[track][heading]") {
  const auto yaw = headings(0.5, 20, 15);
  REQUIRE(yaw.size() == 35);
  double worst_walking = 0.0;
  for (int k = 1; k < 20; ++k) worst_walking = std::max(worst_walking, off(yaw[static_cast<std::size_t>(k)], 0.5 * kPi));
  INFO("worst heading while walking, from its second frame: " << worst_walking << " deg");
  CHECK(worst_walking < 20.0);
  INFO("heading after standing 1.5 s: " << off(yaw[34], 0.5 * kPi) << " deg");
  CHECK(off(yaw[34], 0.5 * kPi) < 20.0);
  SECTION("control: the state's heading starts at the paper's 0 deg and turns only once the velocity is trusted") {
    const auto state = headings(0.0, 20, 15);
    double worst = 0.0;
    for (int k = 1; k < 20; ++k) worst = std::max(worst, off(state[static_cast<std::size_t>(k)], 0.5 * kPi));
    INFO("worst state heading while walking, from its second frame: " << worst << " deg");
    CHECK(worst > worst_walking + 10.0);
  }
}
