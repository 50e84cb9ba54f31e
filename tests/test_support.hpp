// Helpers shared by the tests.
#pragma once

#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

namespace rt::test {

// The real captures, read in place: $RT_DATA_DIR, by default ../shared/data
// relative to the repository root (an empty or missing folder shows the skips
// without moving the real one).
inline std::filesystem::path shared_data() {
  if (const char* p = std::getenv("RT_DATA_DIR"); p != nullptr && *p != '\0') return p;
  return std::filesystem::path(RT_SOURCE_DIR) / ".." / "shared" / "data";
}

// Exit code of a test binary whose tests passed but one of them skipped for
// missing data: tests/CMakeLists.txt gives the [data] tests SKIP_RETURN_CODE 77,
// so CTest reports them "Skipped", never "Passed".
inline constexpr int kSkipReturnCode = 77;
inline bool g_skipped = false;

// RT_REQUIRE_DATA=1 (set by .ci/run): a missing data folder fails the test.
inline bool data_required() {
  const char* v = std::getenv("RT_REQUIRE_DATA");
  return v != nullptr && std::string(v) == "1";
}

// Only a test tagged [data] may depend on the shared data: that tag is what
// gives it the CTest `data` label and the skip return code.
inline bool current_test_tagged_data() {
  const std::string name = Catch::getResultCapture().getCurrentTestName();
  for (const auto& tc : Catch::getRegistryHub().getTestCaseRegistry().getAllTests())
    if (tc.name == name) return std::find(tc.lcaseTags.begin(), tc.lcaseTags.end(), "data") != tc.lcaseTags.end();
  return false;
}

}  // namespace rt::test

// Skips the current test (CTest: "Skipped") when a shared data folder is absent,
// or fails it under RT_REQUIRE_DATA=1. The test must carry the [data] tag.
#define RT_REQUIRE_DATA(path)                                                                                            \
  do {                                                                                                                   \
    REQUIRE(::rt::test::current_test_tagged_data());                                                                     \
    if (!std::filesystem::exists(path)) {                                                                                \
      if (::rt::test::data_required()) FAIL("shared data not found at " << (path).string() << " and RT_REQUIRE_DATA=1"); \
      std::cout << "RT_SKIPPED: shared data not found at " << (path).string() << std::endl;                              \
      ::rt::test::g_skipped = true;                                                                                      \
      return;                                                                                                            \
    }                                                                                                                    \
  } while (0)
