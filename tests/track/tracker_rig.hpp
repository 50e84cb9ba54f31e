// A tracker with its buffers and a seeded generator, for the scenario tests.
#pragma once

#include <random>

#include "core/point_cloud.hpp"
#include "track/tracker.hpp"

namespace rt::test {

// The tracker's tests follow a track from its birth frame: every track is
// published (tracking.publish_min_associations 1; the default, 2, is tested
// on its own in test_tracker_fragments.cpp).
inline TrackingConfig from_birth(TrackingConfig tc) {
  tc.publish_min_associations = 1;
  return tc;
}

struct TrackerRig {
  Tracker tracker;
  std::mt19937 rng;
  PointCloud pc;
  ObjectList out;
  TrackerStats st;

  explicit TrackerRig(unsigned seed, const TrackingConfig& tc = {}, const DetectionConfig& dc = {})
      : tracker(dc, from_birth(tc), 20000), rng(seed) {}
};

}  // namespace rt::test
