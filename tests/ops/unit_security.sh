#!/usr/bin/env bash
# unit_security.sh UNIT [MAX]
#
# Rates the unit with `systemd-analyze security --offline=true`, prints the
# overall exposure and every remaining exposure, and fails when the exposure
# reaches MAX (default 2.0) or when an exposure appears that is not in the
# accepted list below. Each accepted item is justified in docs/operations.md
# ("Service hardening"); a new one needs a reason there and here.
set -euo pipefail
unit=${1:?unit file}
max=${2:-2.0}
command -v systemd-analyze >/dev/null || { echo "SKIP: no systemd-analyze"; exit 77; }

accepted=(
  'PrivateNetwork='                        # needs the host network: sensor UDP, DDS
  'RestrictAddressFamilies=~AF_(INET|INET6)' # UDP sockets for the sensor and DDS
  'RestrictAddressFamilies=~AF_UNIX'       # sd_notify and the journal
  'RestrictAddressFamilies=~AF_NETLINK'    # Cyclone enumerates interfaces (getifaddrs)
  'IPAddressDeny='                         # peers are site-specific: a drop-in can add an allow list
  'DeviceAllow='                           # char-rtc:r, implied by ProtectClock=yes
  'RootDirectory=/RootImage='              # runs from the host's /usr (Debian package)
)

# The exposures are read from the JSON output, which does not depend on the
# locale (the table marks them '✗' under UTF-8 and '-' under LANG=C).
out=$(LC_ALL=C systemd-analyze security --offline=true "$unit" 2>&1) || true
level=$(printf '%s\n' "$out" | sed -n 's/.*Overall exposure level for [^:]*: \([0-9.]*\).*/\1/p')
if [ -z "$level" ]; then
  echo "FAIL: no exposure level in the output:"; printf '%s\n' "$out"; exit 1
fi
echo "exposure level: $level (limit $max)"
json=$(LC_ALL=C systemd-analyze security --offline=true --json=short "$unit" 2>/dev/null) || true
# One line per exposure: WEIGHT<TAB>SETTING; the first line counts the checks read.
items=$(python3 -c '
import json, sys
try:
    checks = json.loads(sys.argv[1])
except ValueError:
    checks = []
print(len(checks))
for c in checks:
    if not c.get("set") and c.get("exposure") not in (None, "0.0"):
        print(c["exposure"] + "\t" + c["name"])
' "$json")
checked=$(head -1 <<< "$items")
if [ "${checked:-0}" -lt 20 ]; then
  echo "FAIL: systemd-analyze --json gave ${checked:-0} checks (expected dozens):"; printf '%s\n' "$json" | head -5; exit 1
fi
echo "checks read: $checked"

status=0
while IFS=$'\t' read -r weight setting; do
  [ -n "$setting" ] || continue
  ok=0
  for a in "${accepted[@]}"; do [ "$setting" = "$a" ] && ok=1; done
  if [ $ok -eq 1 ]; then
    echo "  accepted  $weight  $setting"
  else
    echo "  NEW       $weight  $setting  (justify it in docs/operations.md and in $0, or fix the unit)"
    status=1
  fi
done < <(tail -n +2 <<< "$items")

if awk -v l="$level" -v m="$max" 'BEGIN { exit !(l >= m) }'; then
  echo "FAIL: exposure $level is not below $max"; status=1
fi
exit $status
