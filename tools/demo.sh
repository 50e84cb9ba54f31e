#!/usr/bin/env bash
# The demo command (README quick start): installs, builds, and runs the daemon
# on its embedded default (a simulated intersection, no sensor needed), with
# roadside-echo showing the live tracks it publishes. Ctrl-C stops both.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target roadside-tracker roadside-echo
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$PWD/tests/cyclonedds-loopback.xml}"
build/release/src/daemon/roadside-tracker "$@" 2> >(sed 's/^/[daemon] /' >&2) &
daemon=$!
trap 'kill -TERM $daemon 2>/dev/null; wait $daemon 2>/dev/null' EXIT INT TERM
sleep 1
build/release/tools/echo/roadside-echo
