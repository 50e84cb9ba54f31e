#include "pipeline/process_usage.hpp"

#include <unistd.h>

#include <cstdio>

namespace rt {

ProcessUsage read_process_usage() noexcept {
  ProcessUsage u;
  if (std::FILE* f = std::fopen("/proc/self/stat", "r")) {
    // Field 2 (comm) may hold spaces; skip to after its closing parenthesis.
    char buf[1024];
    const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    buf[n] = '\0';
    const char* p = buf;
    for (const char* q = buf; *q; ++q)
      if (*q == ')') p = q + 1;
    unsigned long utime = 0, stime = 0;
    // Fields after comm: state(3) ... utime(14) stime(15).
    if (std::sscanf(p, " %*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %lu %lu", &utime, &stime) == 2) {
      u.cpu_seconds = static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
    }
  }
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    unsigned long size = 0, resident = 0;
    if (std::fscanf(f, "%lu %lu", &size, &resident) == 2) {
      u.rss_bytes = static_cast<std::uint64_t>(resident) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
    }
    std::fclose(f);
  }
  return u;
}

}  // namespace rt
