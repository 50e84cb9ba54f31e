#!/usr/bin/env bash
# daemon_syscalls.sh UNIT DAEMON [ECHO]
#
# The daemon's end-to-end run (embedded default: the built-in simulated
# intersection) under syscall_filter_check.sh, with the environment systemd
# gives a Type=notify service with WatchdogSec= (NOTIFY_SOCKET, WATCHDOG_USEC,
# JOURNAL_STREAM), a SIGHUP reload half way and a SIGTERM stop. When the
# roadside-echo subscriber is built it runs alongside, so the daemon publishes
# to a matched reader (the DDS write path, not only discovery), and the reader
# must have received object lists, or the test fails.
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

# A private DDS domain so parallel tests and other runs do not interfere.
export CYCLONEDDS_URI="<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>"
if [ -n "$echo_tool" ] && [ -x "$echo_tool" ]; then
  "$echo_tool" --json > "$tmp/echo.out" 2>&1 &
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
  lists=$(grep -c sensor_id "$tmp/echo.out" || true)
  echo "roadside-echo received $lists object lists while the daemon ran"
  if [ "$lists" -eq 0 ]; then
    echo "FAIL: the subscriber received no object list (no matched reader: the DDS write path went unchecked)"
    tail -5 "$tmp/echo.out"; status=1
  fi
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

# 3. DDS Security on (test PKI): Cyclone loads its security plugins (dlopen,
#    under MemoryDenyWriteExecute) and OpenSSL, with a secured subscriber.
if command -v openssl >/dev/null; then
  echo "== 3. DDS Security (builtin plugins, test PKI)"
  pki=$tmp/pki
  "$here/../../tools/security/make-test-pki.sh" "$pki" > /dev/null
  sec() {  # sec IDENTITY -> --set options
    printf -- '--set dds.security.%s ' "identity_ca=$pki/identity_ca.pem" \
      "identity_certificate=$pki/$1/cert.pem" "identity_key=$pki/$1/key.pem" \
      "permissions_ca=$pki/permissions_ca.pem" "governance=$pki/governance.p7s" \
      "permissions=$pki/permissions.p7s"
  }
  domain=$(( 100 + $$ % 100 ))
  if [ -n "$echo_tool" ] && [ -x "$echo_tool" ]; then
    printf 'dds:\n  domain_id: %s\n  security:\n' "$domain" > "$tmp/tc.yaml"
    for kv in identity_ca=$pki/identity_ca.pem identity_certificate=$pki/traffic-centre/cert.pem \
              identity_key=$pki/traffic-centre/key.pem permissions_ca=$pki/permissions_ca.pem \
              governance=$pki/governance.p7s permissions=$pki/permissions.p7s; do
      printf '    %s: %s\n' "${kv%%=*}" "${kv#*=}" >> "$tmp/tc.yaml"
    done
    "$echo_tool" --config "$tmp/tc.yaml" --json > "$tmp/echo-sec.out" 2>&1 &
    sub=$!
  fi
  # shellcheck disable=SC2046
  "$here/syscall_filter_check.sh" "$unit" "${RUN_SECONDS:-6}" -- \
    "$daemon" --set dds.domain_id=$domain $(sec roadside-node) || status=1
  if [ -n "$sub" ]; then
    kill "$sub" 2>/dev/null || true; wait "$sub" 2>/dev/null || true; sub=""
    lists=$(grep -c sensor_id "$tmp/echo-sec.out" || true)
    echo "secured roadside-echo received $lists object lists"
    if [ "$lists" -eq 0 ]; then
      echo "FAIL: the secured subscriber received no object list"; tail -5 "$tmp/echo-sec.out"; status=1
    fi
  fi
fi
exit $status
