#include <catch2/catch.hpp>

#include "core/point_cloud.hpp"

TEST_CASE("PointCloud keeps its capacity across clear()", "[core]") {
  rt::PointCloud pc;
  pc.reserve(1000);
  for (int i = 0; i < 1000; ++i) pc.push_back(1.0F, 2.0F, 3.0F);
  const auto cap = pc.capacity();
  pc.clear();
  REQUIRE(pc.empty());
  REQUIRE(pc.capacity() == cap);
  pc.push_back(4.0F, 5.0F, 6.0F, 7.0F, 8, 9);
  REQUIRE(pc.size() == 1);
  REQUIRE(pc.ring[0] == 8);
  REQUIRE(pc.t_offset_ns[0] == 9U);
}
