#!/usr/bin/env bash
# verify_unit.sh UNIT DAEMON_BINARY
#
# `systemd-analyze verify` on the shipped unit. verify refuses a unit whose
# ExecStart binary does not exist, so the built daemon's path replaces
# /usr/bin/roadside-tracker in a temporary copy. Any diagnostic (verify exits 0
# on unknown keys and only prints a warning) fails the test, and so does a
# missing piece of the hardening the issue requires.
set -euo pipefail
unit=${1:?unit file}
daemon=${2:-}
if [ -z "$daemon" ] || [ ! -x "$daemon" ]; then
  echo "SKIP: the roadside-tracker binary is not built yet (got '${daemon}')"
  exit 77
fi
command -v systemd-analyze >/dev/null || { echo "SKIP: no systemd-analyze"; exit 77; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
name=$(basename "$unit")
sed "s#/usr/bin/roadside-tracker#${daemon}#g" "$unit" > "$tmp/$name"

# --man=no: Documentation= is a URL, and man pages are not installed in CI.
if ! systemd-analyze verify --man=no "$tmp/$name" > "$tmp/out" 2>&1; then
  echo "FAIL: systemd-analyze verify exited non-zero:"; cat "$tmp/out"; exit 1
fi
if [ -s "$tmp/out" ]; then
  echo "FAIL: systemd-analyze verify printed diagnostics:"; cat "$tmp/out"; exit 1
fi
echo "systemd-analyze verify: clean"

# The settings issue 6 requires, by value, so that deleting or weakening one
# fails here and not silently in the field.
required=(
  'Type=notify' 'NotifyAccess=main' 'WatchdogSec=[1-9]' 'Restart=on-failure' 'RestartSec=[1-9]'
  'StartLimitBurst=[1-9]' 'TimeoutStopSec=[1-9]'
  'ExecStart=/usr/bin/roadside-tracker --config /etc/roadside-tracker/roadside-tracker.yaml'
  'ExecReload=/bin/kill -HUP \$MAINPID'
  'DynamicUser=yes' 'ConfigurationDirectory=roadside-tracker'
  'ProtectSystem=strict' 'ProtectHome=yes' 'PrivateTmp=yes' 'NoNewPrivileges=yes'
  'CapabilityBoundingSet=$' 'AmbientCapabilities=$'
  'RestrictAddressFamilies=AF_INET AF_INET6 AF_UNIX AF_NETLINK$'
  'SystemCallFilter=@system-service$' 'SystemCallArchitectures=native'
  'MemoryDenyWriteExecute=yes' 'PrivateDevices=yes' 'RestrictNamespaces=yes'
)
status=0
for key in "${required[@]}"; do
  if ! grep -Eq "^${key}" "$unit"; then
    echo "FAIL: $unit lacks '^${key}'"; status=1
  fi
done
[ $status -eq 0 ] && echo "required settings: all ${#required[@]} present"
exit $status
