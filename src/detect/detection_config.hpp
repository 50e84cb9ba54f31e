// Configuration of the detector (paper, section "Object Detection").
#pragma once

#include "core/config_fields.hpp"

namespace rt {

struct DetectionConfig {
  double cluster_tolerance = 0.35;  // [m] Euclidean clustering distance
  int min_cluster_points = 5;
  int max_cluster_points = 20000;

  template <class V> void visit(V& v) {
    v.field("cluster_tolerance", cluster_tolerance, {.unit = "m", .min = 0.05, .max = 5.0, .doc = "Euclidean clustering tolerance", .live = true});
    v.field("min_cluster_points", min_cluster_points, {.min = 1, .max = 1e6, .doc = "smallest cluster kept", .live = true});
    v.field("max_cluster_points", max_cluster_points, {.min = 1, .max = 1e7, .doc = "largest cluster kept", .live = true});
  }
};

}  // namespace rt
