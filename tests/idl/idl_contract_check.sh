#!/usr/bin/env bash
# idl_contract_check.sh DAEMON ECHO
#
# idl/roadside.idl is the whole DDS contract: a third party builds its own
# subscriber from it with plain `idlc roadside.idl` and `cc` against Debian's
# libddsc, in a folder of its own, and talks to the daemon in other processes
# over loopback.
#   1. Plain idlc compiles the IDL without a warning; the example subscriber
#      (examples/subscriber) and tests/idl/release_probe.c build from it.
#   2. The example receives the daemon's object lists and diagnostics; a late
#      joiner gets the last diagnostics at once (a sample stamped before it
#      started, while the daemon publishes no new one); the next release's
#      subscriber receives from the daemon with its new fields at 0.
#   3. A subscriber whose enums and nested structs have no extensibility (the
#      IDL without those annotations: plain idlc makes them final) is refused:
#      the daemon logs it once per topic and log period with the policy's
#      name, its diagnostics count the refused readers (0 before), the
#      subscriber itself is told, and roadside-echo says so when a writer of
#      such types refuses its readers.
#   4. A publisher of the next release (one trailing field more in
#      TrackedObject, ObjectList and Diagnostics) reaches today's example and
#      roadside-echo with every field of today intact, and the next release's
#      subscriber with the new fields.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
daemon=${1:-}
echo_tool=${2:-}
for b in "$daemon" "$echo_tool"; do
  [ -n "$b" ] && [ -x "$b" ] || { echo "FAIL: binary '$b' is not built (DAEMON ECHO expected)"; exit 1; }
done
for tool in idlc cc; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool missing (tools/install-deps.sh: cyclonedds-tools, build-essential)"; exit 1; }
done

tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
status=0
fail() { echo "FAIL: $*"; status=1; }
pass() { echo "ok: $*"; }

# wait_for FILE REGEX SECONDS: polls FILE until a line matches REGEX (ERE).
wait_for() {
  local end=$(( $(date +%s%N) + $3 * 1000000000 ))
  while [ "$(date +%s%N)" -lt "$end" ]; do
    grep -Eq -- "$2" "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}
count() { grep -Ec -- "$2" "$1" 2>/dev/null || true; }
start() {  # start NAME COMMAND...: stdout to NAME.out, stderr to NAME.err
  local name=$1; shift
  "$@" > "$tmp/$name.out" 2> "$tmp/$name.err" &
  pids+=($!)
}
stop() {  # stop PID: SIGTERM, then wait for the exit
  local pid=$1
  kill -TERM "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}

# Three domains of the tests' range 1-170 (tests/process.hpp: unique_domain),
# one per part, so parts and parallel tests do not meet.
base=$(( ($$ * 7 + 24) % 168 ))
dom_run=$(( base + 1 )) dom_mismatch=$(( base + 2 )) dom_next=$(( base + 3 ))
export CYCLONEDDS_URI="file://$root/tests/cyclonedds-loopback.xml"

echo "== 1. build from the IDL alone (plain idlc, cc, -lddsc) in $tmp"
# The next release: today's IDL with one trailing field more in three structs.
awk '
  /^  struct (TrackedObject|ObjectList|Diagnostics) \{/ { name = $2 }
  name != "" && /^  \};/ {
    if (name == "TrackedObject") print "    double next_object_value;";
    if (name == "ObjectList") print "    uint32 next_list_value;";
    if (name == "Diagnostics") print "    uint64 next_diagnostics_value;";
    name = ""
  }
  { print }' "$root/idl/roadside.idl" > "$tmp/roadside_next.idl"
added=$(diff "$root/idl/roadside.idl" "$tmp/roadside_next.idl" | grep -c '^>' || true)
[ "$added" = 3 ] || fail "the next release's IDL adds $added lines, not 3"
# Today's IDL without the annotations of the enums and nested structs.
awk '
  held != "" { if ($0 !~ /^  (enum |struct (CaseCount|RefusalCount|LatencyStats|StageLatency|TrackSnapshot) )/) print held; held = "" }
  /^  @appendable$/ { held = $0; next }
  { print }' "$root/idl/roadside.idl" > "$tmp/roadside_unannotated.idl"
removed=$(diff "$root/idl/roadside.idl" "$tmp/roadside_unannotated.idl" | grep -c '^<' || true)
[ "$removed" = 7 ] || fail "the unannotated IDL removes $removed annotations, not 7"

build() {  # build DIR IDL SOURCE OUTPUT [CFLAGS...]
  local dir=$tmp/$1 idl=$2 src=$3 out=$4; shift 4
  mkdir -p "$dir"
  cp "$idl" "$dir/roadside.idl"
  (cd "$dir" && idlc roadside.idl 2> idlc.err && cc -o "$out" "$src" roadside.c -I. -lddsc "$@") \
    || { echo "FAIL: building $out in $dir"; cat "$dir/idlc.err"; exit 1; }
}
build today "$root/idl/roadside.idl" "$root/examples/subscriber/roadside_subscriber.c" roadside_subscriber
if [ -s "$tmp/today/idlc.err" ]; then fail "plain idlc warns on idl/roadside.idl: $(cat "$tmp/today/idlc.err")"
else pass "plain idlc roadside.idl: no warning; the example subscriber builds"; fi
build next "$tmp/roadside_next.idl" "$root/tests/idl/release_probe.c" release_probe -DRT_NEXT_RELEASE
build unannotated "$tmp/roadside_unannotated.idl" "$root/examples/subscriber/roadside_subscriber.c" roadside_subscriber
build unannotated "$tmp/roadside_unannotated.idl" "$root/tests/idl/release_probe.c" release_probe
grep -q "No default extensibility provided" "$tmp/unannotated/idlc.err" \
  && pass "the unannotated IDL: idlc warns that its enums and nested structs default to final" \
  || fail "idlc does not warn on the unannotated IDL: $(cat "$tmp/unannotated/idlc.err")"
sub=$tmp/today/roadside_subscriber
next_probe=$tmp/next/release_probe

echo "== 2. the daemon (domain $dom_run) to the example subscriber and the next release's subscriber"
# No periodic diagnostics during the run: the daemon publishes them at start
# and on changes of sensor state only, so a late joiner's sample is history.
start daemon "$daemon" --set dds.domain_id=$dom_run --set node.id=contract-node --set dds.diagnostics_period_s=600
pid_daemon=$!
start early "$sub" $dom_run 60
start next_sub "$next_probe" sub $dom_run 60
if wait_for "$tmp/early.out" '^objects contract-node frame=[0-9]+ .*objects=[1-9]' 30 &&
   wait_for "$tmp/early.out" '^diagnostics contract-node .*frames_processed=' 5; then
  pass "the example received $(count "$tmp/early.out" '^objects contract-node') object lists and the diagnostics"
else
  fail "the example received no object list with objects or no diagnostics from the daemon"
fi
frames=$(sed -n 's/^objects contract-node frame=\([0-9]*\) .*/\1/p' "$tmp/early.out")
printf '%s\n' "$frames" | sort -n -c 2>/dev/null || fail "frames out of order: $frames"
wait_for "$tmp/early.out" '^diagnostics contract-node .*state=0 ' 10 || fail "the daemon's sensor state never got to ok"
# The late joiner's first diagnostics must be stamped before it started. A
# change of sensor state in between (shed frames on a loaded machine) sends a
# newer one, which proves nothing: then it joins again, up to 3 times.
late_ok=0
for attempt in 1 2 3; do
  joined=$(date +%s%N)
  start late "$sub" $dom_run 30
  pid_late=$!
  if ! wait_for "$tmp/late.out" '^diagnostics contract-node ' 5; then
    fail "the late joiner got no diagnostics within 5 s"; break
  fi
  stamp=$(sed -n 's/^diagnostics contract-node stamp_ns=\([0-9]*\) .*/\1/p' "$tmp/late.out" | head -1)
  if [ "$stamp" -lt "$joined" ]; then
    pass "the late joiner got the last diagnostics at once ($(( ($(date +%s%N) - joined) / 1000000 )) ms, stamped $(( (joined - stamp) / 1000000 )) ms before it started)"
    late_ok=1; break
  fi
  echo "the late joiner's first diagnostics is newer than its start (attempt $attempt): the sensor state changed meanwhile"
  [ "$attempt" = 3 ] || stop $pid_late
done
[ $late_ok = 1 ] || [ $status != 0 ] || fail "three late joiners got only diagnostics newer than their start"
wait_for "$tmp/late.out" '^objects contract-node ' 5 && pass "the late joiner receives object lists" \
  || fail "the late joiner received no object list"
if wait_for "$tmp/next_sub.out" '^objects contract-node .*objects=[1-9].*next_object_value=0 next_list_value=0$' 10 &&
   wait_for "$tmp/next_sub.out" '^diagnostics contract-node frames_processed=.* next_diagnostics_value=0$' 5; then
  pass "the next release's subscriber receives the daemon's lists and diagnostics, new fields at 0"
else
  fail "the next release's subscriber did not receive the daemon's samples with the new fields at 0"
fi
if grep -Eq 'next_(object|list|diagnostics)_value=[^0]' "$tmp/next_sub.out"; then fail "a new field not at its default"; fi
grep -q '^refused' "$tmp/early.out" "$tmp/late.out" && fail "a matching subscriber was refused"
grep -q 'refused a reader' "$tmp/daemon.err" && fail "the daemon refused a matching reader: $(grep 'refused a reader' "$tmp/daemon.err")"
stop $pid_daemon

echo "== 3. a subscriber of other types (domain $dom_mismatch) is refused, loudly"
start daemon2 "$daemon" --set dds.domain_id=$dom_mismatch --set node.id=mismatch-node --set log.rate_limit_s=600
pid_daemon2=$!
start echo_diag "$echo_tool" --json --diagnostics --domain $dom_mismatch --timeout 60
wait_for "$tmp/echo_diag.out" '"sensor_id":"mismatch-node".*"reader_refusals":0' 20 \
  && pass "the daemon's diagnostics: reader_refusals 0 with a matching subscriber" \
  || fail "no diagnostics with reader_refusals 0"
start wrong1 "$tmp/unannotated/roadside_subscriber" $dom_mismatch 30
start wrong2 "$tmp/unannotated/roadside_subscriber" $dom_mismatch 30
for w in wrong1 wrong2; do
  if wait_for "$tmp/$w.out" '^refused roadside_objects: incompatible QoS policy 24$' 15 &&
     wait_for "$tmp/$w.out" '^refused roadside_diagnostics: incompatible QoS policy 24$' 5; then
    pass "$w is told its readers are refused (policy 24, type consistency)"
  else
    fail "$w is not told that its readers are refused"
  fi
done
if wait_for "$tmp/daemon2.err" 'refused a reader of roadside_objects: incompatible QoS policy TYPE_CONSISTENCY_ENFORCEMENT' 10 &&
   wait_for "$tmp/daemon2.err" 'refused a reader of roadside_diagnostics: incompatible QoS policy TYPE_CONSISTENCY_ENFORCEMENT' 5; then
  pass "the daemon logs: $(grep -m1 'refused a reader of roadside_objects' "$tmp/daemon2.err")"
else
  fail "the daemon does not log the refused readers: $(cat "$tmp/daemon2.err")"
fi
# Two subscribers, two readers each: 4 distinct refused readers, however often
# Cyclone reports each.
if wait_for "$tmp/echo_diag.out" '"sensor_id":"mismatch-node".*"reader_refusals":4[,}]' 10; then
  pass "the diagnostics count the 4 refused readers: $(grep -o '"reader_refusals":[0-9]*' "$tmp/echo_diag.out" | tail -1)"
else
  fail "the diagnostics do not count 4 refused readers: $(grep -o '"reader_refusals":[0-9]*' "$tmp/echo_diag.out" | tail -1)"
fi
# Three diagnostics samples later (1 Hz), still 4.
seen=$(count "$tmp/echo_diag.out" '"sensor_id":"mismatch-node"')
end=$(( $(date +%s%N) + 10 * 1000000000 ))
while [ "$(count "$tmp/echo_diag.out" '"sensor_id":"mismatch-node"')" -lt $(( seen + 3 )) ] && [ "$(date +%s%N)" -lt "$end" ]; do
  sleep 0.1
done
last=$(grep '"sensor_id":"mismatch-node"' "$tmp/echo_diag.out" | grep -o '"reader_refusals":[0-9]*' | tail -1)
[ "$(count "$tmp/echo_diag.out" '"sensor_id":"mismatch-node"')" -ge $(( seen + 3 )) ] && [ "$last" = '"reader_refusals":4' ] \
  && pass "three diagnostics later: still 4 refused readers" || fail "three diagnostics later: $last, not 4"
# Rate-limited: two subscribers, four readers, one line per topic in the log period.
lines=$(count "$tmp/daemon2.err" 'refused a reader of')
[ "$lines" = 2 ] && pass "rate-limited: 2 log lines for 4 refused readers" || fail "$lines log lines for the refused readers, not 2"
for w in wrong1 wrong2; do
  [ "$(count "$tmp/$w.out" '^objects')" = 0 ] || fail "$w received object lists of a type it cannot read"
done
grep -q 'roadside-echo' "$tmp/echo_diag.err" && fail "roadside-echo was refused by the daemon: $(cat "$tmp/echo_diag.err")"
# roadside-echo is told when a writer of other types refuses its readers.
start wrong_pub "$tmp/unannotated/release_probe" pub $dom_mismatch 30
if wait_for "$tmp/echo_diag.err" 'a writer of roadside_objects refused this reader: incompatible QoS policy TYPE_CONSISTENCY_ENFORCEMENT' 15; then
  pass "roadside-echo says: $(grep -m1 'roadside_objects refused' "$tmp/echo_diag.err")"
else
  fail "roadside-echo does not say that its reader is refused: $(cat "$tmp/echo_diag.err")"
fi
stop $pid_daemon2

echo "== 4. the next release's publisher (domain $dom_next) to today's subscribers"
start next_pub "$next_probe" pub $dom_next 60
start today_sub "$sub" $dom_next 30
start next_sub2 "$next_probe" sub $dom_next 30
start echo_next "$echo_tool" --json --diagnostics --domain $dom_next -n 5 --timeout 30
if wait_for "$tmp/today_sub.out" '^objects probe-node frame=[0-9]+ stamp_ns=[0-9]+ objects=2 first_id=7 x=1.500 class=3$' 15 &&
   wait_for "$tmp/today_sub.out" '^diagnostics probe-node stamp_ns=[0-9]+ state=0 frames_processed=[0-9]+ reader_refusals=3$' 5; then
  pass "today's example receives the next release's lists and diagnostics, today's fields intact"
else
  fail "today's example does not receive the next release's samples intact: $(head -3 "$tmp/today_sub.out")"
fi
grep -q '^refused' "$tmp/today_sub.out" && fail "today's example was refused by the next release's writers"
if wait_for "$tmp/echo_next.out" '"sensor_id": ?"probe-node".*"objects": ?\[\{"id": ?7' 15 &&
   wait_for "$tmp/echo_next.out" '"diagnostics":\{"sensor_id":"probe-node".*"reader_refusals":3' 5; then
  pass "today's roadside-echo receives the next release's lists and diagnostics"
else
  fail "today's roadside-echo does not receive the next release's samples: $(head -3 "$tmp/echo_next.out")"
fi
if wait_for "$tmp/next_sub2.out" '^objects probe-node frame=[0-9]+ objects=2 next_object_value=42.5 next_list_value=42$' 15 &&
   wait_for "$tmp/next_sub2.out" '^diagnostics probe-node frames_processed=[0-9]+ reader_refusals=3 next_diagnostics_value=4242$' 5; then
  pass "the next release's subscriber receives the new fields from the next release's publisher (the control)"
else
  fail "the next release's subscriber does not receive the new fields: $(head -3 "$tmp/next_sub2.out")"
fi

[ $status = 0 ] && echo "PASS" || echo "FAILED"
exit $status
