#!/usr/bin/env bash
# The long fuzz: every target for SECONDS each (default 600) on one core, over
# a corpus kept in BUILD_DIR/fuzz-long (grown across runs). Prints executions,
# time, coverage (libFuzzer's cov: edges and ft: features at the end), peak
# RSS and crashes per target, under the smoke's 1 GB RSS limit; crash inputs stay in BUILD_DIR/fuzz-long/crashes.
# usage: tools/fuzz/run-long.sh [SECONDS] [BUILD_DIR]
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
secs=${1:-600}
build=${2:-$here/../../build/fuzz}
base=$build/fuzz-long
python3 "$here/make-seeds.py" "$base/seeds" >/dev/null
mkdir -p "$base/crashes"
printf '%-15s %12s %8s %8s %8s %8s %8s\n' target executions seconds edges features rss_mb crashes
for t in fuzz_ouster fuzz_velodyne fuzz_hesai fuzz_pcap fuzz_metadata fuzz_config; do
  mkdir -p "$base/corpus/$t"
  cp -n "$base/seeds/$t/"* "$base/corpus/$t/" 2>/dev/null || true
  log=$base/$t.log
  start=$(date +%s)
  "$build/tools/fuzz/$t" -max_total_time="$secs" -max_len=65536 -rss_limit_mb=1024 -print_final_stats=1 \
    -artifact_prefix="$base/crashes/$t-" "$base/corpus/$t" >"$log" 2>&1
  end=$(date +%s)
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  crashes=$(ls "$base/crashes" 2>/dev/null | grep -c "^$t-" || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  printf '%-15s %12s %8s %8s %8s %8s %8s\n' "$t" "${execs:-0}" "$((end - start))" "${cov:-0}" "${ft:-0}" "${rss:-0}" "$crashes"
done
