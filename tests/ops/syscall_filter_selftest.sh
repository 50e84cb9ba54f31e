#!/usr/bin/env bash
# syscall_filter_selftest.sh UNIT
#
# The checker must be able to fail: Cyclone's own ddsperf (a DDS publisher, the
# same library the daemon uses) passes under the shipped unit, and fails under
# a copy whose filter also denies @signal and whose families lack AF_NETLINK.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
unit=${1:?unit}
command -v ddsperf >/dev/null || { echo "SKIP: ddsperf (cyclonedds-tools) is not installed"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export CYCLONEDDS_URI='<CycloneDDS><Domain><General><Interfaces><NetworkInterface name="lo"/></Interfaces></General></Domain></CycloneDDS>'

echo "== ddsperf under the shipped unit (must pass)"
"$here/syscall_filter_check.sh" "$unit" 2 -- ddsperf -D10 pub > "$tmp/good" 2>&1 || {
  cat "$tmp/good"; echo "FAIL: ddsperf broke the shipped filter"; exit 1; }
grep -E '^(filter|calls made|every|socket)' "$tmp/good"

echo "== ddsperf under a weakened unit (must fail)"
sed -e 's/^SystemCallFilter=~@privileged @resources$/&  @signal/' \
    -e 's/^RestrictAddressFamilies=.*/RestrictAddressFamilies=AF_INET AF_INET6 AF_UNIX/' "$unit" > "$tmp/bad.service"
if "$here/syscall_filter_check.sh" "$tmp/bad.service" 2 -- ddsperf -D10 pub > "$tmp/bad" 2>&1; then
  cat "$tmp/bad"; echo "FAIL: the checker accepted a filter that refuses rt_sigaction and netlink"; exit 1
fi
grep -q 'would refuse (EPERM): .*rt_sigaction' "$tmp/bad" || { cat "$tmp/bad"; echo "FAIL: rt_sigaction not reported"; exit 1; }
grep -q 'socket(AF_NETLINK) is outside' "$tmp/bad" || { cat "$tmp/bad"; echo "FAIL: AF_NETLINK not reported"; exit 1; }
grep FAIL "$tmp/bad"
echo "the checker refuses the weakened unit"
