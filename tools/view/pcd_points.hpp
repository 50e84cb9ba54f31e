// Reads the x y z fields of a PCD file (ASCII, binary; float32 fields).
#pragma once

#include <string>
#include <vector>

namespace rt::view {

// x y z interleaved [m]. Throws std::runtime_error naming the file.
std::vector<float> read_pcd_xyz(const std::string& path);

}  // namespace rt::view
