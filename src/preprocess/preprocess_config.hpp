// Configuration of the preprocessing stage (paper, section "Point Cloud Preprocessing").
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/config_fields.hpp"
#include "core/mounting.hpp"
#include "preprocess/background_config.hpp"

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
  double min_range = 0.5;   // [m] returns closer than this are dropped (the pole itself)
  double max_range = 30.0;  // [m] paper: 30 m
  double fov_deg = 120.0;   // [deg] horizontal field of view kept, centred on the sensor's x
  // The sensor's vertical field of view, in its own frame. Points are not cut
  // by it (the sensor has none outside); the tracker uses it, with the range
  // and horizontal limits, to tell a box end cut by the edge of the view from
  // the object's end. Left out of the configuration, it comes from the
  // sensor's metadata (ingest/sensor_view.hpp); these defaults (the paper's
  // E1R-class node, ±45°) apply to a source without metadata (PCD folders).
  double min_elevation_deg = -45.0;  // [deg]
  double max_elevation_deg = 45.0;   // [deg]
  // Vertical angle between adjacent beams (e1r: 90/127 = 0.71; OS1-128: 0.35).
  // How far apart the beams land on a surface tells the detector which gaps
  // are no gaps (fragment joining) and the tracker which box ends are too
  // sparsely sampled to be trusted.
  double beam_spacing_deg = 0.71;  // [deg]
  double ground_z = 0.2;           // [m] p_z,min: points at or below are ground
  // Ground plane: the height threshold applies above a plane z = a x + b y + c
  // fitted (least squares, two passes) to the points within this band of the
  // previous estimate (the first pass: of z = 0), so sloped ground (1 % is
  // 0.3 m at 30 m) is not taken for objects. Object heights are then above
  // that plane. 0 = the flat ground z = 0 of the mounting (the paper's).
  double ground_fit_band = 0.3;       // [m]
  double ground_fit_max_slope = 0.1;  // [1] |a|, |b| above this: the fit is refused (flat ground kept)
  double max_z = 4.5;                 // [m] points above are dropped (canopies, wires)
  std::vector<CropBox> static_boxes;
  double voxel_leaf = 0.1;  // [m] paper: 0.1 m
  // The learned static background (preprocess/background_model.hpp): on by
  // default; static_boxes, where given, are removed as well.
  BackgroundConfig background;

  template <class V> void visit(V& v) {
    v.field("min_range", min_range, {.unit = "m", .min = 0.0, .max = 100.0, .doc = "minimum range from the sensor", .live = true});
    v.field("max_range", max_range, {.unit = "m", .min = 0.1, .max = 500.0, .doc = "maximum range from the sensor", .live = true});
    v.field("fov_deg", fov_deg,
            {.unit = "deg",
             .min = 1.0,
             .max = 360.0,
             .doc = "horizontal field of view kept; left out, narrowed to the horizontal window the sensor sends when that is "
                    "less (docs/sensors.md, the view)",
             .live = true});
    v.field("min_elevation_deg", min_elevation_deg,
            {.unit = "deg",
             .min = -90.0,
             .max = 90.0,
             .doc = "lowest beam's elevation in the sensor frame (tells the tracker where the view ends); left out: from the "
                    "sensor's metadata (docs/sensors.md, the view), the default only without metadata",
             .live = true});
    v.field("max_elevation_deg", max_elevation_deg,
            {.unit = "deg",
             .min = -90.0,
             .max = 90.0,
             .doc = "highest beam's elevation in the sensor frame; left out: from the sensor's metadata",
             .live = true});
    v.field("beam_spacing_deg", beam_spacing_deg,
            {.unit = "deg",
             .min = 0.01,
             .max = 10.0,
             .doc = "vertical angle between adjacent beams of the sensor; left out: the median spacing of the sensor's metadata",
             .live = true});
    v.field("ground_z", ground_z, {.unit = "m", .min = -5.0, .max = 5.0, .doc = "ground removal threshold p_z,min", .live = true});
    v.field("ground_fit_band", ground_fit_band,
            {.unit = "m",
             .min = 0.0,
             .max = 2.0,
             .doc = "band around the ground estimate whose points fit the ground plane (0 = flat ground z = 0)",
             .live = true});
    v.field("ground_fit_max_slope", ground_fit_max_slope,
            {.min = 0.0, .max = 1.0, .doc = "largest ground slope accepted from the plane fit", .live = true});
    v.field("max_z", max_z, {.unit = "m", .min = 0.0, .max = 50.0, .doc = "points above this height are dropped", .live = true});
    v.list("static_boxes", static_boxes, "static objects removed by a crop box (base frame)");
    v.field("voxel_leaf", voxel_leaf, {.unit = "m", .min = 0.01, .max = 2.0, .doc = "voxel grid leaf size", .live = true});
    v.section("background", background, "the learned static background, per beam and azimuth cell");
  }
};

}  // namespace rt
