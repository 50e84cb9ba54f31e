#!/usr/bin/env bash
# Makes (or keeps, when it is up to date) an arm64 sysroot of Debian 12
# packages for the cross build: the packages of tools/arm64/packages.txt and
# their dependencies, unpacked with mmdebstrap's "extract" variant (no
# maintainer scripts run, nothing of the host changes), from the host's own
# apt sources. The package lists and archives stay in it (tools/arm64/check-deb.sh
# reads them).
#   tools/arm64/sysroot.sh [DIR]     (default: build/arm64-sysroot)
set -euo pipefail
cd "$(dirname "$0")/../.."
dir=${1:-${RT_ARM64_SYSROOT:-$PWD/build/arm64-sysroot}}
list=tools/arm64/packages.txt
stamp=$(sha256sum "$list" | cut -d' ' -f1)
if [ -f "$dir/.rt-packages" ] && [ "$(cat "$dir/.rt-packages")" = "$stamp" ]; then
  echo "arm64 sysroot: $dir is up to date"
  exit 0
fi
# Some packages' CMake files name libraries by absolute path (flann's
# liblz4.so, for one): inside a sysroot those paths must start with it.
fix_cmake_paths() {
  local files
  files=$(grep -rlE '[";]/usr/lib/aarch64-linux-gnu/lib[^";]*\.(so|a)' "$1"/usr/lib/cmake "$1"/usr/lib/aarch64-linux-gnu/cmake 2>/dev/null || true)
  for f in $files; do
    sed -i -E 's#([";])/usr/lib/aarch64-linux-gnu/(lib[^";]*\.(so|a))#\1${CMAKE_SYSROOT}/usr/lib/aarch64-linux-gnu/\2#g' "$f"
  done
}

packages=$(grep -v '^#' "$list" | grep -v '^$' | paste -sd, -)
# The host's apt sources (deb822 or one-line files), read by mmdebstrap as they are.
sources=()
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list; do
  [ -s "$f" ] && grep -qE '^(deb |Types:)' "$f" && sources+=("$f")
done
[ ${#sources[@]} -gt 0 ] || { echo "arm64 sysroot: no apt sources in /etc/apt" >&2; exit 1; }
rm -rf "$dir"
mkdir -p "$(dirname "$dir")"
echo "arm64 sysroot: unpacking $packages and their dependencies into $dir"
mmdebstrap --quiet --variant=extract --arch=arm64 --skip=cleanup/apt --include="$packages" bookworm "$dir" "${sources[@]}" </dev/null
fix_cmake_paths "$dir"
echo "$stamp" > "$dir/.rt-packages"
du -sh "$dir"
