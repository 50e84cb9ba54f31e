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

out=$(systemd-analyze security --offline=true "$unit" 2>&1) || true
level=$(printf '%s\n' "$out" | sed -n 's/.*Overall exposure level for [^:]*: \([0-9.]*\).*/\1/p')
if [ -z "$level" ]; then
  echo "FAIL: no exposure level in the output:"; printf '%s\n' "$out"; exit 1
fi
echo "exposure level: $level (limit $max)"

status=0
while IFS= read -r line; do
  setting=$(printf '%s\n' "$line" | awk '{print $2}')
  weight=$(printf '%s\n' "$line" | awk '{print $NF}')
  ok=0
  for a in "${accepted[@]}"; do [ "$setting" = "$a" ] && ok=1; done
  if [ $ok -eq 1 ]; then
    echo "  accepted  $weight  $setting"
  else
    echo "  NEW       $weight  $setting  (justify it in docs/operations.md and in $0, or fix the unit)"
    status=1
  fi
done < <(printf '%s\n' "$out" | grep '^✗')

if awk -v l="$level" -v m="$max" 'BEGIN { exit !(l >= m) }'; then
  echo "FAIL: exposure $level is not below $max"; status=1
fi
exit $status
