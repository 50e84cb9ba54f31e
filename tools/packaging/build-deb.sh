#!/usr/bin/env bash
# build-deb.sh BUILD_DIR OUTDIR
#
# Packs an already built tree (cmake --build --preset release) into
# OUTDIR/roadside-tracker_<version>_<arch>.deb with CPack and prints the
# package's path on its last line. The package test, the install smoke test
# and the Dockerfile all make the package this way.
set -euo pipefail
build=$(cd "${1:?build dir}" && pwd)
out=${2:?output dir}
mkdir -p "$out"
out=$(cd "$out" && pwd)
[ -f "$build/CPackConfig.cmake" ] || { echo "build-deb: $build has no CPackConfig.cmake (configure first)" >&2; exit 1; }
rm -f "$out"/roadside-tracker_*.deb
# cpack's work tree goes in OUTDIR too, so parallel runs do not share it.
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$out" > "$out/cpack.log" 2>&1 || {
  cat "$out/cpack.log" >&2; echo "build-deb: cpack failed" >&2; exit 1; }
deb=$(ls "$out"/roadside-tracker_*.deb)
echo "$deb"
