#!/usr/bin/env bash
# Live UDP figures: the real daemon (roadside-tracker) on the UDP receive path,
# fed by roadside-udp-replay at the sensor's rate (10 Hz), for DURATION seconds.
#   tools/bench/live/run_live.sh [DURATION_S] [SCENARIO]     (default 120 s, S2)
# Prints the daemon's CPU use over the send window (utime + stime from
# /proc/PID/stat, in % of one core), its peak RSS (VmHWM), and from the
# JSON-lines recording the end-to-end latency of every published list
# (sensor time of the frame -> DDS write returned, as the daemon measures it;
# it includes the ~33 ms sweep of the 120 deg window) and the share inside 100 ms.
# RT_LIVE_RTPRIO=N runs the daemon's pipeline threads SCHED_FIFO at priority
# N (pipeline.realtime_priority) and the sender under chrt -f N: the sender
# stands for the sensor, another device, whose pacing the daemon host's load
# must not disturb.
set -euo pipefail
duration=${1:-120}
scenario=${2:-S2}
root=$(cd "$(dirname "$0")/../../.." && pwd)
build=${BUILD:-$root/build/release}
daemon=$build/src/daemon/roadside-tracker
sender=$build/tools/bench/roadside-udp-replay
jsonl=/tmp/roadside-bench-live.jsonl
meta=/tmp/roadside-bench-s2-metadata.json
rm -f "$jsonl"
# The metadata first (the daemon reads it at start): a zero-length run writes it.
"$sender" --scenario "$scenario" --metadata-out "$meta" --port 17502 --duration 0 2>/dev/null
rt=()
sender_prefix=()
if [ -n "${RT_LIVE_RTPRIO:-}" ]; then
  rt=(--set "pipeline.realtime_priority=$RT_LIVE_RTPRIO")
  sender_prefix=(chrt -f "$RT_LIVE_RTPRIO")
fi
"$daemon" -c "$root/tools/bench/live/s2_udp.yaml" "${rt[@]}" >/tmp/roadside-bench-live.log 2>&1 &
dpid=$!
trap 'kill $dpid 2>/dev/null || true' EXIT
sleep 3
hz=$(getconf CLK_TCK)
cpu() { awk '{print $14 + $15}' "/proc/$dpid/stat"; }
c0=$(cpu); t0=$(date +%s.%N)
"${sender_prefix[@]}" "$sender" --scenario "$scenario" --port 17502 --duration "$duration"
c1=$(cpu); t1=$(date +%s.%N)
hwm=$(awk '/VmHWM/{print $2}' "/proc/$dpid/status")
rss=$(awk '/VmRSS/{print $2}' "/proc/$dpid/status")
sleep 1
kill -TERM $dpid; wait $dpid || true
trap - EXIT
python3 - "$jsonl" "$c0" "$c1" "$t0" "$t1" "$hz" "$hwm" "$rss" "$duration" <<'PY'
import json, sys
path, c0, c1, t0, t1, hz, hwm, rss, dur = sys.argv[1:]
lat = []
for line in open(path):
    try:
        lat.append(json.loads(line)["latency_ms"])
    except Exception:
        pass
lat.sort()
n = len(lat)
pick = lambda p: lat[min(n - 1, max(0, int(-(-p * n // 100)) - 1))] if n else float("nan")
cpu = (float(c1) - float(c0)) / float(hz) / (float(t1) - float(t0)) * 100
inside = sum(1 for x in lat if x <= 100.0)
print(f"live UDP run: {dur} s, frames published {n} (expected ~{int(float(dur) * 10)})")
print(f"daemon CPU over the send window: {cpu:.2f} % of one core")
print(f"daemon RSS: peak (VmHWM) {int(hwm) / 1024:.1f} MB, at the end {int(rss) / 1024:.1f} MB")
if n:
    print(f"latency (sensor stamp -> DDS write) ms: p50 {pick(50):.2f} p95 {pick(95):.2f} p99 {pick(99):.2f} p99.9 {pick(99.9):.2f} max {lat[-1]:.2f}")
    print(f"frames inside 100 ms: {inside}/{n} = {100.0 * inside / n:.3f} %")
PY
