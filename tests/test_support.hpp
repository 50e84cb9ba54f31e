// Helpers shared by the tests.
#pragma once

#include <filesystem>
#include <string>

namespace rt::test {

// The real captures beside the repository (../shared/data), read in place.
inline std::filesystem::path shared_data() {
  return std::filesystem::path(RT_SOURCE_DIR) / ".." / "shared" / "data";
}

}  // namespace rt::test

// Skips the current test with a clear message when a shared data folder is absent.
#define RT_REQUIRE_DATA(path)                                                   \
  do {                                                                          \
    if (!std::filesystem::exists(path)) {                                       \
      WARN("SKIPPED: shared data not found at " << (path).string());            \
      return;                                                                   \
    }                                                                           \
  } while (0)
