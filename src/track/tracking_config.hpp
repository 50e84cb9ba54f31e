// Configuration of the tracker (paper, sections "Association" to "Object management").
#pragma once

#include "core/config_fields.hpp"

namespace rt {

struct TrackingConfig {
  double gate_distance = 2.5;  // [m] c_max: association gate on the Euclidean cost
  double t_delete_visible = 1.0;  // [s] paper: 1 s

  template <class V> void visit(V& v) {
    v.field("gate_distance", gate_distance, {.unit = "m", .min = 0.1, .max = 20.0, .doc = "association gate c_max", .live = true});
    v.field("t_delete_visible", t_delete_visible, {.unit = "s", .min = 0.0, .max = 60.0, .doc = "deletion time in visible areas", .live = true});
  }
};

}  // namespace rt
