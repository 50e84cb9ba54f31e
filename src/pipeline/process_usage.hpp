// CPU and memory of this process, from /proc/self.
#pragma once

#include <cstdint>

namespace rt {

struct ProcessUsage {
  double cpu_seconds = 0.0;  // user + system since start
  std::uint64_t rss_bytes = 0;
};

ProcessUsage read_process_usage() noexcept;

}  // namespace rt
