#!/usr/bin/env bash
# Short fuzz smoke for CI: every target over the seed corpus and its past
# crash inputs (tools/fuzz/regressions/TARGET), a few thousand runs each.
# usage: tools/fuzz/smoke.sh [BUILD_DIR] [RUNS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build/fuzz}
runs=${2:-2000}
corpus=$build/fuzz-corpus
python3 "$here/make-seeds.py" "$corpus" >/dev/null
status=0
for t in fuzz_ouster fuzz_velodyne fuzz_hesai fuzz_pcap fuzz_metadata fuzz_config; do
  work=$(mktemp -d)
  cp -r "$corpus/$t/." "$work/" 2>/dev/null || true
  # Inputs that once crashed a target run first, every time (regressions/TARGET).
  if [ -d "$here/regressions/$t" ]; then cp "$here/regressions/$t/"* "$work/"; fi
  if "$build/tools/fuzz/$t" -runs="$runs" -max_len=65536 -rss_limit_mb=1024 "$work" >"$work.log" 2>&1; then
    echo "$t: ok ($(grep -o 'Done [0-9]* runs in [0-9]* second' "$work.log" || echo done))"
  else
    echo "$t: FAILED"; tail -30 "$work.log"; status=1
  fi
  rm -rf "$work" "$work.log"
done
exit $status
