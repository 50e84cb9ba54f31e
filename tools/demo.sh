#!/usr/bin/env bash
# The demo command (README quick start): installs, builds, and runs the daemon
# on its embedded default (a simulated intersection, no sensor needed), with
# roadside-echo showing the live tracks it publishes. Ctrl-C stops both: the
# daemon gets SIGTERM, drains and stops, and the script exits with the
# daemon's status (0 after a clean stop).
# RT_DEMO_BIN=DIR runs the programs already built in DIR (a build tree such as
# build/release) without installing or building anything.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${RT_DEMO_BIN:-}"
if [ -z "$bin" ]; then
  tools/install-deps.sh
  cmake --preset release >/dev/null
  cmake --build --preset release --target roadside-tracker roadside-echo
  bin=build/release
fi
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$PWD/tests/cyclonedds-loopback.xml}"
"$bin/src/daemon/roadside-tracker" "$@" 2> >(sed 's/^/[daemon] /' >&2) &
daemon=$!

stop_daemon() {
  trap - INT TERM EXIT
  local status=0
  if kill -TERM "$daemon" 2>/dev/null; then
    wait "$daemon" || status=$?
  fi
  exit "$status"
}
# Ctrl-C reaches roadside-echo (the foreground program), which returns; the
# trap then stops the daemon. A background job of a script ignores SIGINT, so
# the daemon is stopped by its own signal, SIGTERM.
trap stop_daemon INT TERM EXIT
sleep 1
echo_status=0
"$bin/tools/echo/roadside-echo" || echo_status=$?
trap - INT TERM EXIT
status=0
kill -TERM "$daemon" 2>/dev/null && { wait "$daemon" || status=$?; }
[ "$echo_status" -ne 0 ] && exit "$echo_status"
exit "$status"
