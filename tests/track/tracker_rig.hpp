// A tracker with its buffers and a seeded generator, for the scenario tests.
#pragma once

#include <random>

#include "core/point_cloud.hpp"
#include "track/tracker.hpp"

namespace rt::test {

struct TrackerRig {
  Tracker tracker;
  std::mt19937 rng;
  PointCloud pc;
  ObjectList out;
  TrackerStats st;

  explicit TrackerRig(unsigned seed, const TrackingConfig& tc = {}, const DetectionConfig& dc = {})
      : tracker(dc, tc, 20000), rng(seed) {}
};

}  // namespace rt::test
