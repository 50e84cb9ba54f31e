// Shared by the fuzz targets: feed bytes to a decoder and drain its frames,
// checking the invariants a decoder promises for any input.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "ingest/scan_decoder.hpp"

namespace rt::fuzz {

inline void check_frame(const Frame& f, std::size_t max_points) {
  const auto n = f.points.size();
  if (n > max_points || f.points.y.size() != n || f.points.z.size() != n || f.points.ring.size() != n ||
      f.points.intensity.size() != n || f.points.t_offset_ns.size() != n || !(f.completeness >= 0.0F && f.completeness <= 1.0F)) {
    std::abort();
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(f.points.x[i]) || !std::isfinite(f.points.y[i]) || !std::isfinite(f.points.z[i])) std::abort();
}

// Splits the input into packets of the decoder's size (and one odd tail), so
// frame assembly sees sequences of packets, not only single ones. The popped
// frame is kept across inputs (one frame buffer, of the largest decoder that
// filled it), so buffers circulate between it and the decoder as they do in
// the daemon instead of being allocated anew for every input.
inline void feed_split(ScanDecoder& d, const std::uint8_t* data, std::size_t size, std::size_t packet) {
  static Frame f;
  std::size_t off = 0;
  std::int64_t t = 0;
  while (off < size) {
    const std::size_t n = size - off < packet ? size - off : packet;
    (void)d.feed(data + off, n, t += 100000);
    while (d.pop_frame(f)) check_frame(f, d.max_points_per_frame());
    off += n;
  }
  d.flush();
  while (d.pop_frame(f)) check_frame(f, d.max_points_per_frame());
}

}  // namespace rt::fuzz
