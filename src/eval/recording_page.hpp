// The self-contained animated page of a whole recording: the frames as JSON
// inside the page, drawn on a canvas from above, with play/pause and a slider.
#pragma once

#include <string>
#include <vector>

#include "eval/metrics.hpp"
#include "eval/traffic_view.hpp"

namespace rt::eval {

// Returns the page. `truth` may be empty. With `traffic` (made from the same
// tracks) the page draws its zones, each frame's counts and the events.
std::string recording_html(const std::vector<TrackFrame>& tracks, const std::vector<TruthFrame>& truth, const std::string& title,
                           const TrafficTimeline* traffic = nullptr);

}  // namespace rt::eval
