#!/usr/bin/env bash
# tools/demo.sh stopped with Ctrl-C: SIGINT to its whole process group, as a
# terminal sends it. The script must stop the daemon cleanly and exit 0.
# Usage: demo_sigint.sh BUILD_DIR (holding src/daemon/roadside-tracker and
# tools/echo/roadside-echo). The demo runs on DDS domain 0, which the other
# tests (domains 1-170, tests/process.hpp) do not use.
set -uo pipefail
build="$1"
root="$(cd "$(dirname "$0")/../.." && pwd)"
for p in src/daemon/roadside-tracker tools/echo/roadside-echo; do
  [ -x "$build/$p" ] || { echo "FAIL: $build/$p is not built"; exit 1; }
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export CYCLONEDDS_URI="file://$root/tests/cyclonedds-loopback.xml"
# setsid: the demo leads a process group of its own, like a terminal's job.
RT_DEMO_BIN="$build" setsid "$root/tools/demo.sh" >"$work/out" 2>"$work/err" &
demo=$!
# Up to 60 s for roadside-echo's first received object list.
for _ in $(seq 1 600); do
  [ -s "$work/out" ] && break
  kill -0 "$demo" 2>/dev/null || break
  sleep 0.1
done
if ! [ -s "$work/out" ]; then
  echo "FAIL: roadside-echo printed nothing within 60 s"; cat "$work/err"
  kill -TERM -- "-$demo" 2>/dev/null
  exit 1
fi
kill -INT -- "-$demo"
status=0
for _ in $(seq 1 300); do kill -0 "$demo" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$demo" 2>/dev/null; then
  echo "FAIL: the demo still runs 30 s after SIGINT"; kill -KILL -- "-$demo"; exit 1
fi
wait "$demo" || status=$?
sleep 0.5  # the log filter flushes its last lines
echo "demo exit status after SIGINT: $status"
fail=0
[ "$status" -eq 0 ] || { echo "FAIL: expected exit status 0"; fail=1; }
grep -q 'draining and stopping' "$work/err" || { echo "FAIL: the daemon did not log a clean stop"; fail=1; }
grep -q 'stopped after [0-9]* frames' "$work/err" || { echo "FAIL: the daemon did not log its end"; fail=1; }
# Processes the demo started (its process group, ps -s) still running, zombies aside.
left="$(ps -o pid=,stat=,comm= -s "$demo" 2>/dev/null | awk '$2 !~ /^Z/')"
if [ -n "$left" ]; then
  echo "FAIL: processes the demo started remain:"; echo "$left"; fail=1
  kill -KILL -- "-$demo" 2>/dev/null
fi
[ "$fail" -eq 0 ] || { echo "--- daemon log"; cat "$work/err"; exit 1; }
echo "PASS: $(grep -c . "$work/out") lines from roadside-echo, daemon stopped cleanly, exit 0"
