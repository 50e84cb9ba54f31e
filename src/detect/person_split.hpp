// People in one cluster (the measurement model's "group of people" case).
//
// Road users on foot walking together come closer than the clustering
// tolerance and fall into one cluster, whether or not they had tracks
// before. Their points still show where each body is: seen from above, a
// group is a few columns of points with gaps between them, each as wide as
// one person and as tall as one, each reaching down to the ground. The
// splitter re-clusters a candidate's points in the ground plane at a finer
// tolerance and accepts the split only when every part is such a column.
// A car, a cyclist or a tree stays whole: a car's surface has no gaps of the
// finer tolerance through its whole height, a tree crown does not reach the
// ground, and a part wider than one person rejects the split. The columns a
// vehicle's or a cyclist's side breaks into when seen at a grazing angle
// (the sensor's columns land metres apart along it) are each one column
// thin across the line of sight and long along it, which no person is: they
// reject it too, as does a part in the bearing shadow of another (the far
// end of one body). Parts with less than a quarter of the largest part's
// points are strays, given to the nearest person. A gap in the shadow of a
// static object (a pole in front of a cyclist) is no gap between people.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/point_cloud.hpp"
#include "core/view_limits.hpp"

namespace rt {

struct PersonSplitParams {
  double tolerance = 0.25;         // [m] ground-plane gap that separates two people (0 = off)
  double max_width = 1.0;          // [m] widest footprint side of one person
  double min_across = 0.2;         // [m] a person is at least this wide across the line of sight
  double min_height = 1.2;         // [m] lowest top of one person above the ground
  double max_height = 2.2;         // [m] highest top of one person
  double max_bottom = 0.5;         // [m] a person's lowest point is at most this high (feet, legs)
  std::uint32_t min_points = 5;    // [points] a part with fewer is a stray, given to the nearest part
  std::uint32_t max_points = 800;  // [points] larger candidates are not people
};

class PersonSplitter {
 public:
  // Preallocates for candidates of up to params.max_points points.
  void configure(const PersonSplitParams& params);

  // Splits `ids` (point indices into pts) into people. Returns the number of
  // parts (0: not a group of people, leave it whole). On success part_of()
  // gives each id's part, in the order of `ids`.
  std::size_t split(const PointCloud& pts, const std::vector<std::uint32_t>& ids, const ViewLimits& view) noexcept;
  std::uint32_t part_of(std::size_t k) const noexcept { return label_[k]; }

 private:
  std::uint32_t find(std::uint32_t a) noexcept;

  PersonSplitParams p_;
  std::vector<std::uint32_t> order_, parent_, label_, root_part_;
  struct Part {
    float x0, x1, y0, y1, z0, z1;
    double sx, sy;
    double c0, c1;  // bearing interval about the candidate's centroid bearing [rad]
    double a0, a1;  // extent along that bearing [m]
    std::uint32_t n;
  };
  std::vector<Part> parts_;
};

}  // namespace rt
