#!/usr/bin/env bash
# daemon_syscalls.sh UNIT DAEMON [ECHO]
#
# The daemon's end-to-end run (embedded default: the built-in simulated
# intersection) under syscall_filter_check.sh, with the environment systemd
# gives a Type=notify service with WatchdogSec= (NOTIFY_SOCKET, WATCHDOG_USEC,
# JOURNAL_STREAM), a SIGHUP reload half way and a SIGTERM stop. When the
# roadside-echo subscriber is built it runs alongside, so the daemon publishes
# to a matched reader (the DDS write path, not only discovery).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
unit=${1:?unit}; daemon=${2:-}; echo_tool=${3:-}
if [ -z "$daemon" ] || [ ! -x "$daemon" ]; then
  echo "SKIP: the roadside-tracker binary is not built yet (got '${daemon}')"
  exit 77
fi
tmp=$(mktemp -d)
sub=""
cleanup() { [ -n "$sub" ] && kill "$sub" 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT

# A private DDS domain so parallel tests and other agents do not interfere.
export CYCLONEDDS_URI="<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>"
if [ -n "$echo_tool" ] && [ -x "$echo_tool" ]; then
  "$echo_tool" > "$tmp/echo.out" 2>&1 &
  sub=$!
fi

# As systemd sets them: the notify socket (abstract, nobody listening: the
# daemon's sendmsg still runs), the watchdog period, and a journal stream.
export NOTIFY_SOCKET="@roadside-ops-test-$$"
export WATCHDOG_USEC=2000000
export JOURNAL_STREAM="0:0"
status=0
echo "== 1. embedded default (built-in simulated intersection), recording to JSON lines"
"$here/syscall_filter_check.sh" "$unit" "${RUN_SECONDS:-6}" -- \
  "$daemon" --set output.jsonl="$tmp/recording.jsonl" --set log.level=debug || status=1
if [ -s "$tmp/recording.jsonl" ]; then
  echo "recording: $(wc -l < "$tmp/recording.jsonl") object lists written"
else
  echo "FAIL: the run recorded nothing (did the pipeline run?)"; status=1
fi
if [ -n "$sub" ]; then
  kill "$sub" 2>/dev/null || true; wait "$sub" 2>/dev/null || true; sub=""
  lines=$(grep -c . "$tmp/echo.out" || true)
  echo "roadside-echo printed $lines lines while the daemon ran"
fi

# 2. Live UDP ingest (recvmmsg on the sensor socket), fed with packets the
#    decoder refuses. Runs once the daemon can start with source.type=udp.
port=$(( 20000 + $$ % 20000 ))
udp=(--set source.type=udp --set source.bind_address=127.0.0.1 --set source.port=$port)
probe_out=$(timeout 2 "$daemon" "${udp[@]}" 2>&1 || true)
if ! grep -q 'cannot start' <<< "$probe_out"; then
  echo "== 2. live UDP source on 127.0.0.1:$port"
  ( for _ in $(seq 60); do printf 'not-a-lidar-packet' > /dev/udp/127.0.0.1/$port 2>/dev/null || true; sleep 0.1; done ) &
  feeder=$!
  "$here/syscall_filter_check.sh" "$unit" "${RUN_SECONDS:-6}" -- "$daemon" "${udp[@]}" || status=1
  kill $feeder 2>/dev/null || true
else
  echo "== 2. live UDP source: SKIPPED, the daemon cannot start one yet (source.type=udp)"
fi
exit $status
