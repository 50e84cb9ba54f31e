// PCD files (Point Cloud Library format, v0.7): read every variant (ascii,
// binary, binary_compressed) with any fields in any order and of any PCD type,
// write binary clouds with x y z intensity ring t. Written here instead of
// through PCL to keep PCL out of the daemon's build; the tests prove it reads
// what pcl::PCDWriter writes as pcl::PCDReader does.
#pragma once

#include <string>

#include "core/point_cloud.hpp"

namespace rt {

// Reads x, y, z and, when present, intensity, ring and t/time/timestamp.
// Points with a non-finite coordinate are skipped. Throws std::runtime_error
// naming the file and the problem (a malformed header, data shorter than the
// header says, corrupt compressed data).
void read_pcd(const std::string& path, PointCloud& out);
// Parses PCD bytes held in memory; `origin` names them in messages.
void parse_pcd(const std::string& bytes, const std::string& origin, PointCloud& out);

// Writes a binary PCD with fields x y z intensity (float32), ring (uint16),
// t (uint32, ns after the frame stamp). Throws std::runtime_error on I/O failure.
void write_pcd(const std::string& path, const PointCloud& cloud);

}  // namespace rt
