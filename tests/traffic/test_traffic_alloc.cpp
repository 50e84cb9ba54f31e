// TrafficMeasures::step allocates nothing per frame once constructed: 100
// tracks, 20 zones, intervals closing and events raised while counting.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "alloc_count.hpp"
#include "traffic/traffic_measures.hpp"

namespace {

// 20 lane zones in a grid, lines across them, approaches between neighbours.
rt::TrafficConfig busy_site() {
  rt::TrafficConfig c;
  c.intervals_s = {1.0, 2.0};  // intervals close during the counted frames
  for (int i = 0; i < 20; ++i) {
    rt::TrafficZone z;
    z.name = "lane" + std::to_string(i);
    const double y0 = -40.0 + 4.0 * i;
    z.vertices = {{-50.0, y0}, {50.0, y0}, {50.0, y0 + 3.5}, {-50.0, y0 + 3.5}};
    z.directed = true;
    z.heading_deg = 0.0;
    c.zones.push_back(z);
    c.lines.push_back({"line" + std::to_string(i), {0.0, y0}, {0.0, y0 + 3.5}, 0.0});
    if (i > 0) c.approaches.push_back({"a" + std::to_string(i), "lane" + std::to_string(i - 1), z.name});
  }
  return c;
}

}  // namespace

TEST_CASE("Traffic measures allocate nothing per frame at 100 tracks and 20 zones", "[traffic][alloc]") {
  rt::TrafficMeasures tm(busy_site());
  rt::ObjectList list;
  list.objects.resize(100);
  long events = 0, stats = 0, allocs = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = 0.1 * k;
    list.sensor_stamp_ns = 1'700'000'000'000'000'000LL + static_cast<std::int64_t>(k) * 100'000'000LL;
    for (int i = 0; i < 100; ++i) {
      rt::TrackedObject& o = list.objects[static_cast<std::size_t>(i)];
      o.id = static_cast<std::uint32_t>(i + 1 + (k / 40) * 1000);  // all tracks replaced half way
      o.confirmed = true;
      const bool wrong = i % 10 == 0;  // every tenth drives west: wrong-way events
      const double v = wrong ? -8.0 : 6.0 + 0.1 * i;
      const double y = -38.0 + 4.0 * (i % 20);
      o.state = {-40.0 + 4.0 * (i / 20) + (wrong ? 60.0 : 0.0) + v * t,
                 y + (i % 3 == 0 ? 0.3 * t : 0.0),
                 v,
                 i % 3 == 0 ? 0.3 : 0.0,
                 wrong ? M_PI : 0.0,
                 0.0};
      o.dims = {4.5, 1.8, 1.5};
      o.object_class = i % 7 == 0 ? rt::ObjectClass::kPedestrian : rt::ObjectClass::kCar;
    }
    const long before = g_allocs.load();
    tm.step(list);
    if (k >= 5) allocs += g_allocs.load() - before;
    events += static_cast<long>(tm.events().size());
    stats += static_cast<long>(tm.stats().size());
  }
  CHECK(events > 0);  // the path that raises events ran
  CHECK(stats > 0);   // and the one that closes intervals
  CHECK(allocs == 0);
}
