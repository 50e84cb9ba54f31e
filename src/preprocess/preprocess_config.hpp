// Configuration of the preprocessing stage (paper, section "Point Cloud Preprocessing").
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/config_fields.hpp"
#include "core/mounting.hpp"

namespace rt {

// An axis-aligned box in the base frame whose points are removed (a static object).
struct CropBox {
  std::array<double, 3> min{0.0, 0.0, 0.0};  // [m]
  std::array<double, 3> max{0.0, 0.0, 0.0};  // [m]

  template <class V> void visit(V& v) {
    v.field("min", min, {.unit = "m", .doc = "lower corner x y z in the base frame"});
    v.field("max", max, {.unit = "m", .doc = "upper corner x y z in the base frame"});
  }
};

struct PreprocessConfig {
  double min_range = 0.5;         // [m] returns closer than this are dropped (the pole itself)
  double max_range = 30.0;        // [m] paper: 30 m
  double fov_deg = 120.0;         // [deg] horizontal field of view kept, centred on the sensor's x
  double ground_z = 0.2;          // [m] p_z,min: points at or below are ground
  double max_z = 4.5;             // [m] points above are dropped (canopies, wires)
  std::vector<CropBox> static_boxes;
  double voxel_leaf = 0.1;        // [m] paper: 0.1 m

  template <class V> void visit(V& v) {
    v.field("min_range", min_range, {.unit = "m", .min = 0.0, .max = 100.0, .doc = "minimum range from the sensor", .live = true});
    v.field("max_range", max_range, {.unit = "m", .min = 0.1, .max = 500.0, .doc = "maximum range from the sensor", .live = true});
    v.field("fov_deg", fov_deg, {.unit = "deg", .min = 1.0, .max = 360.0, .doc = "horizontal field of view kept", .live = true});
    v.field("ground_z", ground_z, {.unit = "m", .min = -5.0, .max = 5.0, .doc = "ground removal threshold p_z,min", .live = true});
    v.field("max_z", max_z, {.unit = "m", .min = 0.0, .max = 50.0, .doc = "points above this height are dropped", .live = true});
    v.list("static_boxes", static_boxes, "static objects removed by a crop box (base frame)");
    v.field("voxel_leaf", voxel_leaf, {.unit = "m", .min = 0.01, .max = 2.0, .doc = "voxel grid leaf size", .live = true});
  }
};

}  // namespace rt
