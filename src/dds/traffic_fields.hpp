// The traffic samples' fields beside the plain structs' ones: one list serves
// the publisher (plain -> IDL) and the subscriber (IDL -> plain).
// f(plain_field, idl_field) is called for every field that maps one to one.
#pragma once

#include <cstddef>
#include <type_traits>

#include "roadside.h"
#include "traffic/traffic_measures.hpp"

namespace rt {

template <class Plain, class Idl, class F> void snapshot_fields(Plain& t, Idl& d, F&& f) {
  f(t.id, d.track_id);
  f(t.object_class, d.object_class);
  f(t.x, d.x);
  f(t.y, d.y);
  f(t.vx, d.vx);
  f(t.vy, d.vy);
  f(t.yaw, d.yaw);
  f(t.length, d.length);
  f(t.width, d.width);
  f(t.stamp_ns, d.stamp_ns);
}

template <class Plain, class Idl, class F> void zone_stats_fields(Plain& s, Idl& d, F&& f) {
  f(s.start_ns, d.start_ns);
  f(s.end_ns, d.end_ns);
  f(s.frames, d.frames);
  f(s.occupied_frames, d.occupied_frames);
  f(s.occupancy, d.occupancy);
  for (std::size_t c = 0; c < static_cast<std::size_t>(kNumClasses); ++c) {
    f(s.count[c], d.count[c]);
    f(s.count_against[c], d.count_against[c]);
    f(s.speed_samples[c], d.speed_samples[c]);
    f(s.mean_speed[c], d.mean_speed[c]);
    f(s.p85_speed[c], d.p85_speed[c]);
  }
  f(s.queue_mean_m, d.queue_mean_m);
  f(s.queue_max_m, d.queue_max_m);
  f(s.queue_mean_vehicles, d.queue_mean_vehicles);
  f(s.queue_max_vehicles, d.queue_max_vehicles);
  f(s.headways, d.headways);
  f(s.headway_mean_s, d.headway_mean_s);
  f(s.headway_min_s, d.headway_min_s);
  f(s.gap_mean_s, d.gap_mean_s);
  f(s.gap_min_s, d.gap_min_s);
}

// The two directions of a field.
inline constexpr auto kToIdl = [](const auto& plain, auto& idl) {
  idl = static_cast<std::remove_reference_t<decltype(idl)>>(plain);
};
inline constexpr auto kFromIdl = [](auto& plain, const auto& idl) {
  plain = static_cast<std::remove_reference_t<decltype(plain)>>(idl);
};

}  // namespace rt
