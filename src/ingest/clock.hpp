// Clock readings for stamping and pacing [ns].
#pragma once

#include <cstdint>
#include <ctime>

namespace rt {

inline std::int64_t clock_ns(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
inline std::int64_t realtime_ns() noexcept { return clock_ns(CLOCK_REALTIME); }
inline std::int64_t steady_ns() noexcept { return clock_ns(CLOCK_MONOTONIC); }

}  // namespace rt
