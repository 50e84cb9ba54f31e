// Column-oriented point cloud: the one point container every stage shares.
//
// Columns, not an array of structs, so that a stage touches only the fields it
// needs and the compiler can vectorise the loops. Capacity is reserved once;
// clear() keeps it, so a warm pipeline does not allocate per frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rt {

struct PointCloud {
  std::vector<float> x;                    // [m] in the frame named by the owner
  std::vector<float> y;                    // [m]
  std::vector<float> z;                    // [m]
  std::vector<float> intensity;            // sensor units (reflectivity / signal); 0 when absent
  std::vector<std::uint16_t> ring;         // beam / channel index
  std::vector<std::uint32_t> t_offset_ns;  // time of the point after the frame's stamp [ns]

  std::size_t size() const noexcept { return x.size(); }
  bool empty() const noexcept { return x.empty(); }

  void reserve(std::size_t n) {
    x.reserve(n);
    y.reserve(n);
    z.reserve(n);
    intensity.reserve(n);
    ring.reserve(n);
    t_offset_ns.reserve(n);
  }

  std::size_t capacity() const noexcept { return x.capacity(); }

  void clear() noexcept {
    x.clear();
    y.clear();
    z.clear();
    intensity.clear();
    ring.clear();
    t_offset_ns.clear();
  }

  void push_back(float px, float py, float pz, float i = 0.0F, std::uint16_t r = 0, std::uint32_t t_ns = 0) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    intensity.push_back(i);
    ring.push_back(r);
    t_offset_ns.push_back(t_ns);
  }

  // Every column to n points (new ones zero).
  void resize(std::size_t n) {
    x.resize(n);
    y.resize(n);
    z.resize(n);
    intensity.resize(n);
    ring.resize(n);
    t_offset_ns.resize(n);
  }

  // Shrinks every column to n points (n <= size(): never allocates).
  void truncate(std::size_t n) noexcept { resize(n); }
};

}  // namespace rt
