// The Ouster driver's point (ouster_ros::Point) as a PCL point type, with
// its mixed field types: x y z intensity t reflectivity ring ambient range.
// For the PCD tests and bench-pcd (PCL's reader and writer).
#pragma once

#define PCL_NO_PRECOMPILE
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>

struct EIGEN_ALIGN16 OusterPoint {
  PCL_ADD_POINT4D;
  float intensity;
  std::uint32_t t;
  std::uint16_t reflectivity;
  std::uint16_t ring;
  std::uint16_t ambient;
  std::uint32_t range;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
POINT_CLOUD_REGISTER_POINT_STRUCT(OusterPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(float, intensity, intensity)(std::uint32_t, t, t)(
                                      std::uint16_t, reflectivity,
                                      reflectivity)(std::uint16_t, ring, ring)(std::uint16_t, ambient, ambient)(std::uint32_t,
                                                                                                                range, range))
