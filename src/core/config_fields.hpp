// The schema protocol that every room's configuration struct follows.
//
// A config struct describes its own fields with a template member
//
//   template <class V> void visit(V& v) {
//     v.field("leaf_size", leaf_size, {.unit = "m", .min = 0.01, .max = 2.0,
//                                      .doc = "voxel grid leaf"});
//     v.choice("type", type, {{"udp", Kind::kUdp}, {"pcap", Kind::kPcap}}, {.doc = "..."});
//     v.section("clustering", clustering, "Euclidean clustering");
//     v.list("static_boxes", static_boxes, "boxes removed from every frame");
//   }
//
// so the YAML reader, the validator and the generated configuration reference
// all come from one description, and the room's header needs no YAML include.
// Supported field types: bool, integers, float, double, std::string,
// std::vector<double>, std::array<double, N>, std::vector<std::array<double, 2>>.
#pragma once

#include <limits>

namespace rt {

struct FieldInfo {
  const char* unit = "";
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  const char* doc = "";
  bool live = false;     // may change on SIGHUP without a restart
  bool polygon = false;  // a list of [x, y]: a simple polygon of at least 3 vertices
};

}  // namespace rt
