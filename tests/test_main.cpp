// Catch2's main, plus one exit code: a run whose tests all passed but one of
// them skipped for missing shared data exits rt::test::kSkipReturnCode.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "test_support.hpp"

int main(int argc, char* argv[]) {
  const int rc = Catch::Session().run(argc, argv);
  if (rc == 0 && rt::test::g_skipped) return rt::test::kSkipReturnCode;
  return rc;
}
