#!/usr/bin/env bash
# The arm64 .deb from the cross build, and its checks:
#   - Depends: the runtime packages of the binaries' NEEDED libraries, from
#     the shlibs files of the sysroot's arm64 packages (what dpkg-shlibdeps
#     reads; it cannot search a sysroot's files itself);
#   - CPack builds roadside-tracker_<version>_arm64.deb;
#   - dpkg-deb -I / -c: architecture arm64, the programs are aarch64 ELF files;
#   - apt-get install --simulate of the .deb on an empty Debian 12 arm64 system
#     (the sysroot's package lists): every dependency resolves.
#   tools/arm64/check-deb.sh ARM64_BUILD SYSROOT
set -euo pipefail
cd "$(dirname "$0")/../.."
build=$(cd "$1" && pwd) sysroot=$(cd "$2" && pwd)
debs=$sysroot/var/cache/apt/archives
programs=(roadside-tracker roadside-echo roadside-sim roadside-eval roadside-view roadside-decode roadside-calibrate roadside-bench)
cmake --build "$build" --target "${programs[@]}"

# Depends from the NEEDED entries (sonames) of the installed programs.
bins=()
for p in "${programs[@]}"; do
  f=$(find "$build" -type f -name "$p" -perm -u+x | head -1)
  [ -n "$f" ] && bins+=("$f")
done
depends=$(python3 - "$debs" "${bins[@]}" <<'EOF'
import pathlib, re, subprocess, sys
debs, bins = pathlib.Path(sys.argv[1]), sys.argv[2:]
needed = set()
for b in bins:
    out = subprocess.run(["aarch64-linux-gnu-objdump", "-p", b], capture_output=True, text=True, check=True).stdout
    needed |= set(re.findall(r"^\s*NEEDED\s+(\S+)", out, re.M))
shlibs = {}
for deb in sorted(debs.glob("*.deb")):
    r = subprocess.run(["dpkg-deb", "--info", str(deb), "shlibs"], capture_output=True, text=True)
    for line in r.stdout.splitlines():
        f = line.split(None, 2)
        if len(f) == 3 and not f[0].endswith(":"):
            name, ver, dep = f
            shlibs[f"{name}.so.{ver}"] = dep
            shlibs[f"{name}-{ver}.so"] = dep
missing = sorted(n for n in needed if n not in shlibs)
if missing:
    sys.exit("check-deb: no shlibs entry in the sysroot's packages for " + ", ".join(missing))
print(", ".join(sorted({shlibs[n] for n in needed})))
EOF
)
echo "check-deb: Depends: $depends"

rm -rf "$build/package"
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$build/package" -D CPACK_DEBIAN_PACKAGE_DEPENDS="$depends" >/dev/null
deb=$(ls "$build"/package/roadside-tracker_*_arm64.deb)
echo "check-deb: $deb ($(du -h "$deb" | cut -f1))"
dpkg-deb -I "$deb"
[ "$(dpkg-deb -f "$deb" Architecture)" = arm64 ] || { echo "check-deb: not an arm64 package" >&2; exit 1; }
dpkg-deb -c "$deb" | awk '{print $6}' | grep -E '^\./usr/bin/' | sort
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
dpkg-deb -x "$deb" "$tmp/root"
for p in "$tmp"/root/usr/bin/*; do
  file -b "$p" | grep -q 'ARM aarch64' || { echo "check-deb: $p is not an aarch64 program: $(file -b "$p")" >&2; exit 1; }
done
echo "check-deb: every program in /usr/bin is an aarch64 ELF file"

# A fresh Debian 12 arm64 system: no package installed, the sysroot's apt lists.
mkdir -p "$tmp/state" "$tmp/cache/archives/partial"
: >"$tmp/state/status"
apt_opts=(-o APT::Architecture=arm64 -o APT::Architectures=arm64 -o Dir::State::status="$tmp/state/status"
          -o Dir::State::Lists="$sysroot/var/lib/apt/lists" -o Dir::Cache="$tmp/cache"
          -o Dir::Etc::SourceList="$sysroot/etc/apt/sources.list" -o Dir::Etc::SourceParts="$sysroot/etc/apt/sources.list.d"
          -o Debug::NoLocking=1)
if ! apt-get "${apt_opts[@]}" install --simulate --no-install-recommends "$deb" >"$tmp/sim.log" 2>&1; then
  cat "$tmp/sim.log"
  echo "check-deb: the dependencies do not resolve on Debian 12 arm64" >&2
  exit 1
fi
grep -c '^Inst ' "$tmp/sim.log" | sed 's/^/check-deb: apt-get --simulate on an empty arm64 system: packages to install: /'
grep '^Inst roadside-tracker' "$tmp/sim.log"
