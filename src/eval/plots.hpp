// The evaluator's pictures (PNG through cairo): bird's-eye trajectories, box
// plots of the deviations (like the paper's figures), the latency histogram with
// the 100 ms deadline, the existence histogram of true against false tracks,
// and one frame seen from above for roadside-view.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "eval/metrics.hpp"
#include "eval/traffic_view.hpp"

namespace rt::eval {

// Writes trajectories.png, deviations.png, existence.png and (when the tracks
// carry latencies) latency.png into `dir` (created). Returns the files written.
// Throws std::runtime_error when a file cannot be written.
std::vector<std::string> write_plots(const std::string& dir, const std::vector<TruthFrame>& truth,
                                     const std::vector<TrackFrame>& tracks, const EvalResult& result);

// A lane (drawn or learned) to draw under a frame: its polygon and direction.
struct LaneView {
  std::vector<std::array<double, 2>> vertices;  // [m] base frame
  double heading = 0.0;                         // [rad] direction of travel
};

struct FrameView {
  std::vector<float> points;  // x y z interleaved, base frame [m] (may be empty)
  const TrackFrame* tracks = nullptr;
  const TruthFrame* truth = nullptr;
  double x_min = -2, x_max = 32, y_min = -26, y_max = 26;  // [m] shown area
  double fov_deg = 120, range_m = 30;                      // the sensor's wedge, drawn faintly
  std::string title;
  std::vector<LaneView> lanes;  // drawn under the points, with an arrow each
  // The traffic stage's zones, their counts after frame traffic_frame and the
  // events found up to it (the last 3 s of them strong), over the points.
  const TrafficTimeline* traffic = nullptr;
  std::size_t traffic_frame = 0;
  double stamp = 0.0;  // [s] the frame's sensor time (for the events)
};
// One frame from above: points, truth boxes (dashed), track boxes with ids and velocity arrows.
void draw_frame_png(const std::string& path, const FrameView& view, int width_px = 1000);

}  // namespace rt::eval
