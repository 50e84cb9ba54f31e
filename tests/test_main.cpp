// Catch2's main, with two rules for every test binary:
// - warnings NoAssertions and NoTests are always on: a test case that checked
//   nothing fails, and so does a run whose test spec matched no test case (a
//   ';' in a TEST_CASE name splits it for CTest). Catch2 2 takes one --warn
//   on its command line, so they are set here rather than by CTest;
// - a run whose tests all passed but one of them skipped for missing shared
//   data exits rt::test::kSkipReturnCode (CTest: "Skipped").
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "test_support.hpp"

int main(int argc, char* argv[]) {
  Catch::Session runner;
  if (const int rc = runner.applyCommandLine(argc, argv); rc != 0) return rc;
  auto& cd = runner.configData();
  cd.warnings = static_cast<Catch::WarnAbout::What>(cd.warnings | Catch::WarnAbout::NoAssertions | Catch::WarnAbout::NoTests);
  const int rc = runner.run();
  if (rc == 0 && rt::test::g_skipped) return rt::test::kSkipReturnCode;
  return rc;
}
