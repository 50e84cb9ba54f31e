#!/usr/bin/env bash
# cyclone_unicast_check.sh PROBE
#
# The unicast-peers Cyclone configurations of docs/operations.md (tools/packaging/examples)
# work: with their example addresses replaced by loopback, a node publishing
# roadside_objects and a traffic-centre subscriber find each other with
# multicast off; and, in a second domain at the same time, a node and a
# subscriber whose peer lists name neither of them (192.0.2.1, unreachable) do
# not: discovery is only by the peers (so the check can fail).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
probe=${1:-}
[ -n "$probe" ] && [ -x "$probe" ] || { echo "SKIP: no secure_probe binary (rt_idl not built)"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ex=$root/tools/packaging/examples
for f in node traffic-centre; do
  sed -e 's/192\.0\.2\.10/127.0.0.1/g; s/198\.51\.100\.20/127.0.0.1/g' "$ex/cyclonedds-$f.xml" > "$tmp/$f.xml"
done
# Both on one host: the node's fixed index 0 and the subscriber's auto index differ.
for f in node traffic-centre; do
  sed -e 's#<Peer address="127.0.0.1"/>#<Peer address="192.0.2.1"/>#' "$tmp/$f.xml" > "$tmp/lost-$f.xml"
done
domain=$(( 100 + $$ % 100 ))
marker="unicast-$$"
start() {  # start OUT CONFIG DOMAIN ROLE SECONDS
  RT_DDS_DOMAIN=$3 CYCLONEDDS_URI=file://$tmp/$2.xml "$probe" "$4" "$5" "$marker" > "$tmp/$1" 2> "$tmp/$1.err" &
}
start pub node $domain pub 4
start lostpub lost-node $((domain + 1)) pub 4
sleep 0.3
start sub traffic-centre $domain sub 3
start lost lost-traffic-centre $((domain + 1)) sub 3
wait || true
echo "node:        $(sed -n 's/^result: //p' "$tmp/pub")"
echo "subscriber:  $(sed -n 's/^result: //p' "$tmp/sub")"
echo "wrong peer:  $(sed -n 's/^result: //p' "$tmp/lost")"
status=0
n=$(sed -n 's/^result: received \([0-9]*\)$/\1/p' "$tmp/sub")
[ -n "$n" ] && [ "$n" -gt 0 ] || { echo "FAIL: the traffic centre received nothing"; cat "$tmp/sub.err" "$tmp/pub.err"; status=1; }
grep -qx 'result: received 0' "$tmp/lost" || { echo "FAIL: a subscriber without the node as peer received data (multicast leaked?)"; status=1; }
exit $status
