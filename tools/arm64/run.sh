#!/usr/bin/env bash
# The arm64 pass, from a fresh Debian 12 x86-64 machine:
#   1. installs the cross toolchain, qemu-user and mmdebstrap (apt);
#   2. makes the arm64 sysroot of Debian 12 packages (tools/arm64/sysroot.sh);
#   3. cross-builds the daemon, roadside-decode, roadside-bench and the unit,
#      pipeline and decoder (ingest) test binaries (build/arm64);
#   4. runs those tests under qemu-user (ctest -L 'unit|pipeline|ingest');
#   5. compares the arm64 outputs with the x86-64 build's, computed in the same
#      run (tools/arm64/compare-digests.sh; the release preset's build);
#   6. builds the arm64 .deb with CPack and checks it (tools/arm64/check-deb.sh).
# RT_ARM64_STEPS (default "deps sysroot build test digest package") picks steps.
# RT_ARM64_QUICK=1 builds and runs only the decoder (ingest) and pipeline tests
# (the part tools/test.sh runs: see docs/development.md, "arm64").
# The sysroot is kept in RT_ARM64_SYSROOT (default ~/.cache/roadside-tracker/
# arm64-sysroot) and made again only when tools/arm64/packages.txt changes.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
steps=${RT_ARM64_STEPS:-deps sysroot build test digest package}
sysroot=${RT_ARM64_SYSROOT:-${XDG_CACHE_HOME:-$HOME/.cache}/roadside-tracker/arm64-sysroot}
quick=${RT_ARM64_QUICK:-0}
build=${RT_ARM64_BUILD:-$root/build/arm64}
export RT_ARM64_SYSROOT=$sysroot
has() { [[ " $steps " == *" $1 "* ]]; }
t0=$(date +%s)
lap() { echo "=== arm64: $1 done ($(( $(date +%s) - t0 )) s since start)"; }

if has deps; then
  missing=()
  for p in crossbuild-essential-arm64 qemu-user-static mmdebstrap binutils-aarch64-linux-gnu cyclonedds-tools cmake ninja-build pkg-config python3; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
  lap deps
fi

if has sysroot; then
  tools/arm64/sysroot.sh "$sysroot"
  lap sysroot
fi

labels='unit|pipeline|ingest'
[ "$quick" = 1 ] && labels='pipeline|ingest'
# The test binaries of those labels (tests/*/CMakeLists.txt).
test_targets() {
  python3 - "$root/tests" "$labels" <<'EOF'
import pathlib, re, sys
for f in sorted(pathlib.Path(sys.argv[1]).glob("*/CMakeLists.txt")):
    for m in re.finditer(r"rt_test\(\s*(\w+)(.*?)\)\s*$", f.read_text(), re.S | re.M):
        label = re.search(r"LABELS\s+(\w+)", m.group(2))
        if (label.group(1) if label else "unit") in sys.argv[2].split("|"):
            print(m.group(1))
EOF
}

if has build; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S . -B "$build" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$root/tools/arm64/toolchain.cmake" \
    -DRT_ARM64_SYSROOT="$sysroot" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRT_WERROR=ON -DCMAKE_SKIP_INSTALL_ALL_DEPENDENCY=ON \
    "${launcher[@]}" >/dev/null
  programs=(roadside-tracker roadside-decode roadside-bench)
  [ "$quick" = 1 ] && programs=()
  # shellcheck disable=SC2046
  cmake --build "$build" --target "${programs[@]}" $(test_targets)
  lap build
fi

if has test; then
  # Each binary under qemu-aarch64 (the toolchain's CMAKE_CROSSCOMPILING_EMULATOR);
  # a program of the build that a test starts runs behind it too (RT_EMULATOR:
  # tests/process.hpp, tools/scenegen.py). Cyclone DDS on loopback without
  # multicast: qemu-user does not emulate IP_MULTICAST_IF, so a participant
  # with the default configuration fails.
  qemu=$(command -v qemu-aarch64-static || command -v qemu-aarch64)
  RT_EMULATOR="$qemu -L $sysroot" CYCLONEDDS_URI=file://$root/tools/arm64/cyclonedds-unicast.xml \
    ctest --test-dir "$build" -L "$labels" --output-on-failure
  lap test
fi

if has digest; then
  tools/arm64/compare-digests.sh "$root/build/release" "$build" "$sysroot"
  lap digest
fi

if has package; then
  tools/arm64/check-deb.sh "$build" "$sysroot"
  lap package
fi
echo "=== arm64: all steps passed ($(( $(date +%s) - t0 )) s)"
