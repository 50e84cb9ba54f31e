// A simulator scenario: the sensor, its mounting, the static scene, the actors
// and the effects. Plain structs; scenario_yaml.cpp fills them from a file and
// default_scenario.cpp builds the embedded intersection.
//
// Frames: every position is in the base frame (x forward along the sensor's
// yaw, y left, z up, origin on the ground below the sensor; core/mounting.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mounting.hpp"
#include "core/object_list.hpp"

namespace rt::sim {

enum class UdpProfile : std::uint8_t {
  kRng19Rfl8Sig16Nir16 = 0,  // fw >= 2.2 single-return profile (32 B header, 12 B column header)
  kLegacy = 1,               // fw <= 2.1 (16 B column header, 4 B status per column)
};

struct SensorSpec {
  // "e1r" (120 x 90 deg directional), an Ouster: "os1-32", "os1-64",
  // "os1-128" (45 deg vertical), "os0-32", "os0-64", "os0-128" (90 deg
  // vertical), a Velodyne: "vlp-16" (+-15 deg), "vlp-32c" (-25..+15 deg), or a
  // Hesai: "pandar64" (-25..+15 deg); the Velodyne and Hesai presets spin a
  // full turn at 10 Hz (window_deg 360, no columns, profile, serial, init_id).
  std::string preset = "e1r";
  double window_deg = 120.0;    // [deg] Ouster presets: 120 (column window centred on +x) or 360 (every column);
                                // a scenario file's Velodyne / Hesai preset: 360
  int columns = 0;              // Ouster presets: columns a turn, 512, 1024 or 2048 (the lidar mode);
                                // 0 = 1024 at 10 Hz, 512 at 20 Hz
  double max_range_m = 30.0;    // [m] returns beyond are dropped (no return)
  double min_range_m = 0.5;     // [m] returns closer are dropped
  double frame_rate_hz = 10.0;  // [Hz] 10 or 20
  UdpProfile profile = UdpProfile::kRng19Rfl8Sig16Nir16;
  std::uint64_t serial = 992200000123ULL;  // 40-bit serial number in the packet header
  std::uint32_t init_id = 4242;            // 24-bit initialisation id
};

struct GroundSpec {
  double slope_x = 0.0;        // dz/dx [m/m]
  double slope_y = 0.0;        // dz/dy [m/m]
  double reflectivity = 12.0;  // [0..255] Ouster reflectivity units
  double height(double x, double y) const noexcept { return slope_x * x + slope_y * y; }
};

struct PoleSpec {
  double x = 0, y = 0;   // [m] foot
  double radius = 0.12;  // [m]
  double height = 6.0;   // [m] above the ground at the foot
};

struct WallSpec {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 0;  // [m] centre line on the ground
  double height = 3.0;                    // [m]
  double thickness = 0.3;                 // [m]
};

struct TreeSpec {
  double x = 0, y = 0;           // [m] trunk foot
  double trunk_radius = 0.15;    // [m]
  double trunk_height = 2.5;     // [m] crown centre sits at trunk_height + crown_radius
  double crown_radius = 1.8;     // [m]
  double sway_amplitude = 0.25;  // [m] horizontal sway of the crown centre in the wind
  double sway_hz = 0.4;          // [Hz]
  double porosity = 0.35;        // fraction of rays that pass through the crown
};

struct Waypoint {
  double x = 0, y = 0;  // [m]
  double speed = -1.0;  // [m/s] speed from this waypoint on; < 0 = keep the previous
  double stop_s = 0.0;  // [s] stop here for this long (0 = no stop)
};

struct ActorSpec {
  int id = 0;
  ObjectClass cls = ObjectClass::kCar;
  double l = 4.5, w = 1.8, h = 1.5;  // [m]
  double start_s = 0.0;              // [s] the actor appears at its first waypoint
  double speed = 8.0;                // [m/s] initial target speed
  double yaw_deg = 0.0;              // [deg] heading of a parked actor (one waypoint)
  double accel = 1.5;                // [m/s^2] comfortable acceleration
  double decel = 2.5;                // [m/s^2] comfortable braking
  double lateral_accel = 2.0;        // [m/s^2] limits the speed in turns
  double turn_radius = 6.0;          // [m] corners are rounded with about this radius
  double reflectivity = 40.0;        // [0..255]
  std::vector<Waypoint> waypoints;
};

// Class sizes used when a scenario gives none [m]: l w h.
std::array<double, 3> default_size(ObjectClass c) noexcept;

struct ShakeSpec {
  double peak_accel = 0.0;  // [m/s^2] peak linear acceleration of the sensor head (0 = off)
  double pitch_hz = 1.3;    // [Hz] pole oscillation about the base-frame y axis
  double roll_hz = 1.7;     // [Hz] about the x axis
};

struct EffectsSpec {
  double range_noise_m = 0.02;  // [m] standard deviation of the range noise
  double dropout = 0.005;       // probability that a return is lost
  bool rolling_shutter = true;  // actors move during the sweep: one time per column
  ShakeSpec shake;
};

struct Scenario {
  std::string name = "scenario";
  std::string source;  // file it came from, for messages ("<built-in>")
  std::uint64_t seed = 1;
  double duration_s = 10.0;                                   // [s]
  std::int64_t start_epoch_ns = 1700000000LL * 1000000000LL;  // sensor time of scenario t = 0 [ns]
  SensorSpec sensor;
  MountingConfig mounting;
  // What the sensor is mounted on: "pole", "gantry" (over the road) or
  // "building"; empty when not given. A label for the scoring tools (the
  // gantry figures of tools/accuracy.py): the simulation does not use it.
  std::string structure;
  GroundSpec ground;
  EffectsSpec effects;
  std::vector<PoleSpec> poles;
  std::vector<WallSpec> walls;
  std::vector<TreeSpec> trees;
  std::vector<ActorSpec> actors;
};

// Reads a scenario YAML file. Throws std::runtime_error naming the file and key.
Scenario load_scenario(const std::string& path);
// Parses scenario YAML text; `source` names it in error messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source);
// The embedded default: a busy intersection in front of the paper's node.
Scenario default_scenario();

}  // namespace rt::sim
