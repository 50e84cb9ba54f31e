// A tracker with its buffers and a seeded generator, for the scenario tests.
#pragma once

#include <random>

#include "core/point_cloud.hpp"
#include "track/tracker.hpp"

namespace rt::test {

// The tracker's tests follow a track from its birth frame: every track is
// published, confirmed or not (tracking.publish_min_associations 1 and
// publish_tentative; the defaults, 2 and false, are tested on their own in
// test_tracker_fragments.cpp and test_existence.cpp).
inline TrackingConfig from_birth(TrackingConfig tc) {
  tc.publish_min_associations = 1;
  tc.publish_tentative = true;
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
