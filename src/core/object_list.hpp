// The tracker's output: one list of tracked objects per processed frame.
//
// Plain structs; the DDS and JSON edges convert them once, at the edge.
// Frames: "base" is the frame on the ground (z = 0) right below the sensor,
// x forward along the sensor's yaw, z up. "map" is a local metric frame
// (east, north, up) at the configured origin; lat/lon are WGS84.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace rt {

enum class ObjectClass : std::uint8_t {
  kPedestrian = 0,
  kCyclist = 1,
  kMotorcycle = 2,
  kCar = 3,
  kTruck = 4,
  kOther = 5,
};
inline constexpr int kNumClasses = 6;

inline const char* class_name(ObjectClass c) noexcept {
  switch (c) {
    case ObjectClass::kPedestrian: return "pedestrian";
    case ObjectClass::kCyclist: return "cyclist";
    case ObjectClass::kMotorcycle: return "motorcycle";
    case ObjectClass::kCar: return "car";
    case ObjectClass::kTruck: return "truck";
    case ObjectClass::kOther: return "other";
  }
  return "other";
}

struct TrackedObject {
  std::uint32_t id = 0;
  // State in the base frame: x y [m], vx vy [m/s], yaw [rad, CCW from +x], yaw_rate [rad/s].
  std::array<double, 6> state{};
  std::array<double, 36> covariance{};               // row-major 6x6, same order as state
  double z = 0.0;                                    // box centre height [m]
  std::array<double, 3> dims{};                      // l w h [m]
  std::array<double, 3> dims_std{};                  // [m]
  double existence = 0.0;                            // [0, 1]
  bool confirmed = false;                            // tracking.confirm_existence reached (else tentative)
  std::array<double, kNumClasses> class_probs{};     // instantaneous, indexed by ObjectClass
  std::array<double, kNumClasses> class_smoothed{};  // temporally smoothed
  ObjectClass object_class = ObjectClass::kOther;    // argmax of class_smoothed
  double age_s = 0.0;                                // time since birth [s]
  double since_update_s = 0.0;                       // time since last associated detection [s]
  std::uint32_t num_points = 0;                      // points of the last associated cluster
  std::uint32_t age_frames = 0;
  // Georeferenced position.
  double map_x = 0.0;    // east [m]
  double map_y = 0.0;    // north [m]
  double map_yaw = 0.0;  // [rad, CCW from east]
  double lat = 0.0;      // [deg]
  double lon = 0.0;      // [deg]
};

struct ObjectList {
  std::uint64_t frame_seq = 0;
  std::int64_t sensor_stamp_ns = 0;    // sensor time of the frame (UNIX epoch) [ns]
  std::vector<TrackedObject> objects;  // capacity reserved once
};

}  // namespace rt
