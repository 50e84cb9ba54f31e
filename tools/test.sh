#!/usr/bin/env bash
# The test command (README quick start, and what CI runs): installs what the
# tests need, checks the sources' format, then builds and runs every test
# four ways:
#   0. format: every tracked C/C++ file matches .clang-format (tools/format.sh --check);
#   1. release build (warnings are errors): every test, then clang-tidy with
#      .clang-tidy over src/ and tools/ on its compile database (tools/tidy.sh);
#   2. ASan + UBSan build: the unit and end-to-end tests;
#   3. TSan build: the pipeline tests (the only code with threads);
#   4. libFuzzer build: a short fuzz smoke of every decoder, the pcap path and the config parser;
#   5. with RT_TEST_ARM64=1, the arm64 cross build: the decoder (ingest) and
#      pipeline tests under qemu-user (tools/arm64/run.sh with RT_ARM64_QUICK=1).
#      It is off by default: on the 2-core machine it takes about 25 minutes the
#      first time (the arm64 sysroot 9, the build 8, the tests 9) and would put
#      this command over its 60 minutes (docs/development.md, "arm64").
# Set RT_TEST_QUICK=1 to run the release pass only.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

tools/install-deps.sh

summary=()
echo "=== format: tools/format.sh --check"
tools/format.sh --check
summary+=("format: every tracked C/C++ file matches .clang-format")
run_pass() {  # name, preset, build targets ("" = all), ctest args...
  local name=$1 preset=$2 targets=$3; shift 3
  echo "=== $name: configure and build (preset $preset)"
  cmake --preset "$preset" >/dev/null
  # shellcheck disable=SC2086
  cmake --build --preset "$preset" ${targets:+--target $targets}
  echo "=== $name: tests"
  local log; log=$(mktemp)
  if ! ctest --preset "$preset" "$@" 2>&1 | tee "$log"; then
    echo "=== $name: FAILED"; exit 1
  fi
  grep -E '^[0-9]+% tests passed' "$log" | tail -1 | sed "s/^/$name: /" > "$log.sum"
  summary+=("$(cat "$log.sum")")
  rm -f "$log" "$log.sum"
}

run_pass release release ""
echo "=== tidy: tools/tidy.sh build/release (clang-tidy over src/ and tools/)"
tools/tidy.sh build/release 2 || { echo "=== tidy: FAILED"; exit 1; }
summary+=("tidy: no finding over src/ and tools/")
if [ "${RT_TEST_QUICK:-0}" != 1 ]; then
  run_pass asan asan "" -LE 'ops|soak'
  run_pass tsan tsan "test_spsc_ring test_pipeline test_recording" -L pipeline
  echo "=== fuzz: build the libFuzzer targets (clang) and run the smoke over the seed corpus"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz --target fuzz_ouster fuzz_velodyne fuzz_hesai fuzz_pcap fuzz_metadata fuzz_config
  tools/fuzz/smoke.sh build/fuzz
  summary+=("fuzz: smoke over every target passed")
  if [ "${RT_TEST_ARM64:-0}" = 1 ]; then
    echo "=== arm64: cross build, decoder and pipeline tests under qemu-user"
    RT_ARM64_QUICK=1 RT_ARM64_STEPS="deps sysroot build test" tools/arm64/run.sh
    summary+=("arm64: decoder and pipeline tests passed under qemu-user")
  fi
fi

echo "=== summary ($(( $(date +%s) - start )) s)"
printf '%s\n' "${summary[@]}"
