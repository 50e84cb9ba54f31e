#!/usr/bin/env bash
# Short fuzz smoke for CI: every target over the seed corpus and its past
# crash inputs (tools/fuzz/regressions/TARGET), a few thousand runs each.
# usage: tools/fuzz/smoke.sh [BUILD_DIR] [RUNS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build/fuzz}
runs=${2:-2000}
corpus=$build/fuzz-corpus
# The seeds are cut from the shared captures. Without them every decoder
# target would start from an empty corpus: said loudly, and a failure under
# RT_REQUIRE_DATA=1 (CI has the data).
seeds_log=$(python3 "$here/make-seeds.py" "$corpus" ${RT_DATA_DIR:+"$RT_DATA_DIR"}) || {
  echo "FAILED: make-seeds.py"; exit 1; }
no_data=0
if grep -q 'no shared data' <<< "$seeds_log"; then
  no_data=1
  if [ "${RT_REQUIRE_DATA:-0}" = 1 ]; then echo "FAILED: $seeds_log (RT_REQUIRE_DATA=1)"; exit 1; fi
  echo "WARNING: $seeds_log: the decoder targets run from their regression inputs only"
fi
status=0
for t in fuzz_ouster fuzz_velodyne fuzz_hesai fuzz_pcap fuzz_metadata fuzz_config; do
  work=$(mktemp -d)
  if [ -d "$corpus/$t" ]; then cp -r "$corpus/$t/." "$work/"; fi
  seeds=$(find "$work" -type f | wc -l)
  # Every target but fuzz_config has seeds cut from the data: none is an error.
  if [ "$t" != fuzz_config ] && [ "$no_data" = 0 ] && [ "$seeds" -eq 0 ]; then
    echo "$t: FAILED, no seed cut from the shared data"; status=1; rm -rf "$work"; continue
  fi
  # Inputs that once crashed a target run first, every time (regressions/TARGET).
  if [ -d "$here/regressions/$t" ]; then cp "$here/regressions/$t/"* "$work/"; fi
  if "$build/tools/fuzz/$t" -runs="$runs" -max_len=65536 -rss_limit_mb=1024 "$work" >"$work.log" 2>&1; then
    # libFuzzer's closing line says the runs were made; without it nothing was checked.
    if done_line=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$work.log"); then
      echo "$t: ok ($seeds seeds, $done_line)"
    else
      echo "$t: FAILED, no 'Done N runs' line"; tail -30 "$work.log"; status=1
    fi
  else
    echo "$t: FAILED"; tail -30 "$work.log"; status=1
  fi
  rm -rf "$work" "$work.log"
done
exit $status
