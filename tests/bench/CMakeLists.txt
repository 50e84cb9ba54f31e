# Smoke test only: roadside-bench runs and writes valid JSON. Never a timed pass/fail test.
rt_test(test_bench_smoke SOURCES test_bench_smoke.cpp LIBS nlohmann_json::nlohmann_json LABELS unit)
add_dependencies(test_bench_smoke roadside-bench)
target_compile_definitions(test_bench_smoke PRIVATE RT_BENCH_EXE="$<TARGET_FILE:roadside-bench>")
