#!/usr/bin/env bash
# package_check.sh BUILD_DIR [PROGRAM...]
#
# Builds the .deb with tools/packaging/build-deb.sh and checks it without
# installing: the files (dpkg-deb -c) including every PROGRAM under /usr/bin,
# the control fields and conffiles (dpkg-deb -I), that no -dev package is a
# dependency, that the packed unit/config/IDL are the repository's, and that
# apt can resolve every dependency (apt-get install --simulate).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:?build dir}; shift
for tool in cpack dpkg-deb apt-get; do
  command -v $tool >/dev/null || { echo "SKIP: $tool is not installed"; exit 77; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
deb=$("$root/tools/packaging/build-deb.sh" "$build" "$tmp/out" | tail -1)
echo "package: $(basename "$deb") ($(stat -c %s "$deb") bytes)"
status=0
fail() { echo "FAIL: $*"; status=1; }

dpkg-deb -c "$deb" | awk '{print $NF}' | sed 's#^\./#/#' > "$tmp/files"
expected=(
  /lib/systemd/system/roadside-tracker.service
  /etc/roadside-tracker/roadside-tracker.yaml
  /usr/share/roadside-tracker/roadside.idl
  /usr/share/doc/roadside-tracker/README.md
  /usr/share/doc/roadside-tracker/copyright
  /usr/share/doc/roadside-tracker/examples/cyclonedds-node.xml
  /usr/share/doc/roadside-tracker/examples/cyclonedds-traffic-centre.xml
  /usr/share/roadside-tracker/security/make-test-pki.sh
)
for p in "$@"; do expected+=("/usr/bin/$p"); done
for f in "${expected[@]}"; do grep -qx "$f" "$tmp/files" || fail "$f is not in the package"; done
echo "files: $(grep -vc '/$' "$tmp/files") (expected ones present: ${#expected[@]} checked)"
if grep -E '^/(usr/)?(include|lib/.*\.a$|lib/cmake)' "$tmp/files"; then fail "development files in the package"; fi

dpkg-deb -I "$deb" > "$tmp/info"
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = roadside-tracker ] || fail "Package is '$(field Package)'"
[ "$(field Architecture)" = "$(dpkg --print-architecture)" ] || fail "Architecture '$(field Architecture)' is not the host's"
depends=$(field Depends)
echo "Depends: $depends"
if tr ',' '\n' <<< "$depends" | grep -E -- '-dev( |$)'; then fail "depends on a -dev package"; fi
if [ $# -gt 0 ]; then
  # dpkg-shlibdeps must have turned the binaries' NEEDED entries into packages.
  for lib in libddsc0debian libc6; do
    grep -q "$lib" <<< "$depends" || fail "Depends lacks $lib (dpkg-shlibdeps did not run?)"
  done
fi
dpkg-deb -e "$deb" "$tmp/control"
grep -qx /etc/roadside-tracker/roadside-tracker.yaml "$tmp/control/conffiles" \
  || fail "the config is not a conffile"
for s in postinst prerm postrm; do
  [ -x "$tmp/control/$s" ] || fail "no executable $s"
  sh -n "$tmp/control/$s" || fail "$s is not valid sh"
done

dpkg-deb -x "$deb" "$tmp/root"
cmp -s "$tmp/root/lib/systemd/system/roadside-tracker.service" "$root/systemd/roadside-tracker.service" \
  || fail "packed unit differs from systemd/roadside-tracker.service"
cmp -s "$tmp/root/usr/share/roadside-tracker/roadside.idl" "$root/idl/roadside.idl" \
  || fail "packed IDL differs from idl/roadside.idl"
if [ -f "$root/config/default.yaml" ]; then
  cmp -s "$tmp/root/etc/roadside-tracker/roadside-tracker.yaml" "$root/config/default.yaml" \
    || fail "packed config differs from config/default.yaml"
fi
for p in "$@"; do
  if readelf -S "$tmp/root/usr/bin/$p" | grep -q "\.debug_info"; then fail "/usr/bin/$p is not stripped"; fi
done

# Every dependency resolvable from this machine's apt sources/status.
if apt-get install --simulate -o Debug::NoLocking=1 "$deb" > "$tmp/apt" 2>&1; then
  grep -E '^(Inst|Conf) roadside-tracker' "$tmp/apt" | head -2
  echo "apt-get install --simulate: dependencies resolvable"
else
  cat "$tmp/apt"; fail "apt-get install --simulate failed"
fi
exit $status
