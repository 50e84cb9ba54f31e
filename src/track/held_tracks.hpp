// The tracks held by the learned background (parked vehicles that became
// part of it), saved next to the model (preprocess.background.state_dir) so
// that a restart with the saved model keeps them: the model removes their
// returns from the first frame on, and no detection would start them again.
//
// A text file, one track a line (x y yaw l w h and the class probabilities,
// base frame), after a header naming the mounting; a file of another
// mounting is discarded, like the model.
#pragma once

#include <string>
#include <vector>

#include "core/mounting.hpp"
#include "track/tracker.hpp"

namespace rt {

std::string held_tracks_path(const std::string& dir);
// Written to a temporary file, then renamed. False, with `error` set, on failure.
bool save_held_tracks(const std::string& dir, const MountingConfig& mounting, const std::vector<Tracker::HeldTrack>& held,
                      std::string& error);
// False when absent (`message` empty) or discarded (`message` says why).
bool load_held_tracks(const std::string& dir, const MountingConfig& mounting, std::vector<Tracker::HeldTrack>& held,
                      std::string& message);

}  // namespace rt
