// Configuration of the learned static background (preprocess.background).
#pragma once

#include <string>

#include "core/config_fields.hpp"

namespace rt {

struct BackgroundConfig {
  // Off by default: with the model instead of crop boxes the random test
  // scenes still lose MOTA (docs/site.md).
  bool enabled = false;
  int rings = 128;             // beams modelled (a beam index at or above is passed through)
  int azimuth_cells = 2048;    // cells per turn (a power of two); at least the sensor's columns
  int neighbour_cells = 2;     // a return is compared with the background of this many cells each side in azimuth
  double learn_s = 8.0;        // [s] a range seen this long (net of the frames that see through it) becomes background
  double park_s = 60.0;        // [s] a range nearer than a learned background (a parked vehicle) becomes background after this
  double margin = 0.6;         // [m] a return nearer than the background by more is foreground
  double margin_rel = 0.01;    // [1] and by more than this fraction of its range
  double spread_factor = 3.0;  // [1] and by more than this many times the cell's learned spread
  int update_every =
      8;  // [frames] each cell learns from one frame in this many, staggered by block of returns (classification: every frame)
  // Off by default: on the random train scenes with shake it helps some
  // and hurts others (docs/site.md).
  bool shake_compensation = false;  // compare each return in the beam it has at the reference attitude (the pole's shake)
  double stale_s = 5.0;             // [s] no frame for this long: the model is stale
  std::string state_dir = "/var/lib/roadside-tracker";  // the model is saved here (systemd StateDirectory=); "" = not saved
  double save_period_s = 600.0;                         // [s] saved this often (and at shutdown); 0 = at shutdown only

  template <class V> void visit(V& v) {
    v.field("enabled", enabled, {.doc = "learn the static background per beam and azimuth cell and remove it"});
    v.field("rings", rings, {.min = 1, .max = 256, .doc = "beams modelled; returns of higher beam indices are passed through"});
    v.field("azimuth_cells", azimuth_cells,
            {.min = 256, .max = 8192, .doc = "azimuth cells per turn, a power of two, at least the sensor's columns"});
    v.field("neighbour_cells", neighbour_cells,
            {.min = 0,
             .max = 8,
             .doc = "a return is background when not nearer than the background of the cells this many either side in azimuth"});
    v.field("learn_s", learn_s,
            {.unit = "s",
             .min = 0.5,
             .max = 3600.0,
             .doc = "a range seen this long, net of the frames that see through it, becomes background",
             .live = true});
    v.field("park_s", park_s,
            {.unit = "s",
             .min = 1.0,
             .max = 86400.0,
             .doc = "a range nearer than the learned background (a parked vehicle) becomes background after this",
             .live = true});
    v.field("margin", margin,
            {.unit = "m",
             .min = 0.01,
             .max = 5.0,
             .doc = "a return nearer than the background by more than this is foreground",
             .live = true});
    v.field("margin_rel", margin_rel, {.min = 0.0, .max = 0.5, .doc = "and by more than this fraction of its range", .live = true});
    v.field("spread_factor", spread_factor,
            {.min = 0.0,
             .max = 20.0,
             .doc = "and by more than this many times the cell's learned spread (swaying crowns, flags)",
             .live = true});
    v.field("update_every", update_every,
            {.unit = "frames",
             .min = 1,
             .max = 16,
             .doc = "each cell learns from one frame in this many (a power of two, staggered by block of returns); every frame "
                    "is classified",
             .live = true});
    v.field("shake_compensation", shake_compensation,
            {.doc = "estimate the sensor's tilt each frame from the ground plane against its long-term mean (the pole's shake) "
                    "and compare each return in the beam it has at that attitude",
             .live = true});
    v.field("stale_s", stale_s,
            {.unit = "s", .min = 0.1, .max = 3600.0, .doc = "no frame for this long: the model is reported stale", .live = true});
    v.field("state_dir", state_dir, {.doc = "directory the model is saved to and loaded from (empty: not saved)"});
    v.field("save_period_s", save_period_s,
            {.unit = "s",
             .min = 0.0,
             .max = 86400.0,
             .doc = "the model is saved this often and at shutdown (0: at shutdown only)",
             .live = true});
  }
};

}  // namespace rt
