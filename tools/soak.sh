#!/usr/bin/env bash
# Soak: runs the daemon in real time on a simulated scene for a while and
# reports what must stay flat: RSS at the start and the end, deadline misses,
# and frames lost (with shedding off, every assembled frame must be processed).
#
#   tools/soak.sh [SECONDS] [BUILD_DIR] [SCENARIO.yaml]
#   tools/soak.sh 3600            # the one-hour soak
#   tools/soak.sh 120             # the CI version (tests/faults runs it)
#
# Exit 0 when RSS grew by at most RT_SOAK_RSS_MB (default 8 MB) after the
# warm-up and no frame was lost; 1 otherwise. Deadline misses are reported;
# with RT_SOAK_STRICT=1 (the documented one-hour run on a quiet machine) any
# miss fails too. The CI version does not assert timing: CI machines are shared.
# RT_SOAK_RTPRIO=N runs the pipeline threads SCHED_FIFO at priority N
# (pipeline.realtime_priority), as a node that shares its CPU with other work
# would be configured; the one-hour run on the shared development machine
# used RT_SOAK_RTPRIO=10. RT_SOAK_LOG=FILE keeps the daemon's log.
# RT_SOAK_PROBE=1 also runs a stall probe beside the daemon: a SCHED_FIFO
# thread (when allowed) that sleeps 5 ms at a time and logs every wake-up more
# than 25 ms late, with its wall-clock time, so that a late frame can be told
# apart from a machine that stopped running everything at once.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-3600}
build=${2:-build/release}
scenario=${3:-}
limit_mb=${RT_SOAK_RSS_MB:-8}
warmup=10
daemon=$build/src/daemon/roadside-tracker
echo_bin=$build/tools/echo/roadside-echo
[ -x "$daemon" ] && [ -x "$echo_bin" ] || { echo "soak: build $build first" >&2; exit 2; }

export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/tests/cyclonedds-loopback.xml}
domain=$(( 201 + $$ % 30 ))  # tests use 1-170, tools/accuracy.py 171-200
work=$(mktemp -d)
ppid=
trap 'kill $dpid $epid $ppid 2>/dev/null || true; rm -rf "$work"' EXIT

args=(--set "dds.domain_id=$domain" --set pipeline.shedding=none --set dds.diagnostics_period_s=1
      --set "pipeline.realtime_priority=${RT_SOAK_RTPRIO:-0}")
[ -n "$scenario" ] && args+=(--set "source.scenario=$scenario")
"$daemon" "${args[@]}" 2> "$work/daemon.log" &
dpid=$!
"$echo_bin" --json --diagnostics --domain "$domain" > "$work/echo.jsonl" &
epid=$!

if [ "${RT_SOAK_PROBE:-0}" = 1 ]; then
  probe=(python3 -u -c '
import time, datetime
last = time.monotonic()
while True:
    time.sleep(0.005)
    now = time.monotonic()
    late = (now - last - 0.005) * 1000
    if late > 25:
        print(f"{datetime.datetime.now():%Y-%m-%d %H:%M:%S.%f} wake-up {late:.1f} ms late", flush=True)
    last = now
')
  if [ "${RT_SOAK_RTPRIO:-0}" != 0 ] && chrt -f 1 true 2>/dev/null; then probe=(chrt -f "$RT_SOAK_RTPRIO" "${probe[@]}"); fi
  "${probe[@]}" > "$work/probe.log" &
  ppid=$!
fi

# 0 when the daemon is gone (the summary then says so and fails).
rss_kb() { awk '/^VmRSS/ {print $2}' /proc/$dpid/status 2>/dev/null || echo 0; }
sleep "$warmup"
rss_start=$(rss_kb)
sleep $(( seconds > warmup ? seconds - warmup : 1 ))
rss_end=$(rss_kb)
kill -TERM $dpid 2>/dev/null || true
# Under set -e a failed wait would end the script before its summary.
set +e; wait $dpid; rc=$?; set -e
sleep 1
kill $epid 2>/dev/null || true
if [ -n "$ppid" ]; then
  kill $ppid 2>/dev/null || true
  echo "soak: stall probe: $(wc -l < "$work/probe.log") wake-ups more than 25 ms late"
  sed 's/^/soak: probe: /' "$work/probe.log"
fi

# Each late frame's warning names the stage its time went to.
grep -h "over the .* deadline" "$work/daemon.log" | sed 's/^/soak: /' || true
[ -n "${RT_SOAK_LOG:-}" ] && cp "$work/daemon.log" "$RT_SOAK_LOG"

python3 - "$work/echo.jsonl" "$rss_start" "$rss_end" "$limit_mb" "$rc" "$seconds" "${RT_SOAK_STRICT:-0}" <<'PY'
import json, sys
path, rss0, rss1, limit, rc, seconds = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
strict = sys.argv[7] == "1"
diags = []
lists = 0
for line in open(path):
    j = json.loads(line)
    if "diagnostics" in j: diags.append(j["diagnostics"])
    else: lists += 1
print(f"soak: daemon exit code {rc}")
if not diags or rss0 == 0 or rss1 == 0:
    print(f"soak: FAIL: {len(diags)} diagnostics received, RSS {rss0} / {rss1} kB (the daemon did not run the whole time)")
    sys.exit(1)
d = diags[-1]
lost = d["frames_assembled"] - d["frames_processed"] - d["frames_shed"]
growth = (rss1 - rss0) / 1024.0
print(f"soak: {seconds} s real time, {d['frames_processed']} frames processed, {lists} object lists received")
print(f"soak: RSS after warm-up {rss0/1024:.1f} MB, at the end {rss1/1024:.1f} MB, growth {growth:+.1f} MB (limit {limit} MB)")
print(f"soak: deadline misses {d['deadline_misses']}, frames shed {d['frames_shed']}, frames lost {lost}")
print(f"soak: end-to-end latency mean {d['end_to_end']['mean_ms']:.2f} ms, p99 {d['end_to_end']['p99_ms']:.2f} ms; cpu {d['cpu_percent']:.1f} % of one core")
ok = rc == 0 and growth <= limit and lost == 0 and d["frames_shed"] == 0 and (not strict or d["deadline_misses"] == 0)
print("soak: PASS" if ok else "soak: FAIL")
sys.exit(0 if ok else 1)
PY
