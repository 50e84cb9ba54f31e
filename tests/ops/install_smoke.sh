#!/usr/bin/env bash
# install_smoke.sh BUILD_DIR
#
# Installs the .deb on this machine (dpkg -i), runs the installed daemon's
# --check-config on the installed default config and systemd-analyze verify on
# the installed unit (now its ExecStart exists), then removes and purges the
# package and checks that none of its files is left. Needs root; skips when a
# roadside-tracker package is already installed (it is not ours to replace).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:?build dir}
[ "$(id -u)" -eq 0 ] || { echo "SKIP: dpkg -i needs root"; exit 77; }
if [[ $(dpkg-query -W -f='${Status}' roadside-tracker 2>/dev/null || true) == *installed* ]]; then
  echo "SKIP: a roadside-tracker package is already installed here"; exit 77
fi
tmp=$(mktemp -d)
installed=0
cleanup() {
  if [ $installed -eq 1 ]; then dpkg -P roadside-tracker > /dev/null 2>&1 || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
deb=$("$root/tools/packaging/build-deb.sh" "$build" "$tmp/out" | tail -1)
dpkg-deb -c "$deb" | awk '{print $NF}' | sed 's#^\./#/#' | grep -v '/$' > "$tmp/files"
grep -qx /usr/bin/roadside-tracker "$tmp/files" \
  || { echo "SKIP: the package has no /usr/bin/roadside-tracker yet (daemon not built)"; exit 77; }

status=0
dpkg -i "$deb"
installed=1
echo "== roadside-tracker --config /etc/roadside-tracker/roadside-tracker.yaml --check-config"
if ! /usr/bin/roadside-tracker --config /etc/roadside-tracker/roadside-tracker.yaml --check-config; then
  echo "FAIL: --check-config on the installed config"; status=1
fi
echo "== systemd-analyze verify /lib/systemd/system/roadside-tracker.service"
if ! out=$(systemd-analyze verify --man=no /lib/systemd/system/roadside-tracker.service 2>&1) || [ -n "$out" ]; then
  echo "FAIL: verify of the installed unit: $out"; status=1
fi
[[ $(dpkg-query -W -f='${Conffiles}\n' roadside-tracker) == *" /etc/roadside-tracker/roadside-tracker.yaml "* ]] \
  || { echo "FAIL: dpkg does not list the config as a conffile"; status=1; }

dpkg -r roadside-tracker
[ -f /etc/roadside-tracker/roadside-tracker.yaml ] \
  || { echo "FAIL: dpkg -r removed the conffile (it must stay until purge)"; status=1; }
dpkg -P roadside-tracker
installed=0
left=0
while IFS= read -r f; do
  if [ -e "$f" ]; then echo "FAIL: $f is left after purge"; left=1; fi
done < "$tmp/files"
[ -e /etc/roadside-tracker ] && { echo "FAIL: /etc/roadside-tracker is left after purge"; left=1; }
[ $left -eq 0 ] && echo "purged: none of the package's $(wc -l < "$tmp/files") files is left"
[ $left -eq 0 ] || status=1
exit $status
