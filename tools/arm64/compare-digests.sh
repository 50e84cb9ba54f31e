#!/usr/bin/env bash
# The same outputs on x86-64 and on arm64 (under qemu-user), both computed now:
#   - the decoders: roadside-decode of every shared capture (one PCD a frame),
#     digested with sha256 over the frames' files;
#   - the stages: roadside-bench --digest over the benchmark scenarios
#     (FNV-1a of every frame's points and tracks). The stages' own arithmetic
#     gives the same bits on both ISAs (no contraction, the Kalman filter's
#     products and rt::erfc / rt::norm2d instead of Eigen's and glibc's). The
#     x86-64 build runs once more with glibc's FMA variants of libm switched
#     off: glibc's exp, log, sin, atan2, ... give arm64's bits on x86-64 only
#     through those variants (on a CPU with FMA), so that digest shows what a
#     CPU without FMA computes. A scenario whose digest differs passes only
#     when that run changes the x86-64 digest too (the difference is libm's).
# Prints one line a case and fails on any other difference.
#   tools/arm64/compare-digests.sh AMD64_BUILD ARM64_BUILD SYSROOT
# AMD64_BUILD is built here (its roadside-decode and roadside-bench) when needed.
set -euo pipefail
cd "$(dirname "$0")/../.."
amd=$1 arm=$2 sysroot=$3
data=${RT_SHARED_DATA:-$PWD/../shared/data}
frames=${RT_DIGEST_FRAMES:-20}
qemu=$(command -v qemu-aarch64-static || command -v qemu-aarch64)
if [ ! -d "$amd" ]; then
  cmake --preset release >/dev/null
fi
cmake --build "$amd" --target roadside-decode roadside-bench >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0 same=0

digest_dir() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum | sha256sum | cut -c1-16); }

# name | family | metadata | pcap | extra options
cases=(
  "velodyne_vlp16|velodyne|nebula/velodyne_vlp16/VLP16.yaml|nebula/velodyne_vlp16/DERIVED_velodyne_vlp16_from_bag.pcap|--velodyne-model VLP16"
  "velodyne_vlp16_ros|velodyne|nebula/velodyne_vlp16/VLP16.yaml|nebula/velodyne_vlp16/DERIVED_velodyne_vlp16_from_bag.pcap|--velodyne-model VLP16 --ros-azimuth"
  "velodyne_vlp32c|velodyne|nebula/velodyne_vlp32c/VLP32.yaml|nebula/velodyne_vlp32c/DERIVED_velodyne_vlp32c_from_bag.pcap|--velodyne-model VLP32C --cut-azimuth 180"
  "velodyne_vls128|velodyne|nebula/velodyne_vls128/VLS128.yaml|nebula/velodyne_vls128/DERIVED_velodyne_vls128_from_bag.pcap|--velodyne-model VLS128"
  "velodyne_vls128_ros|velodyne|nebula/velodyne_vls128/VLS128.yaml|nebula/velodyne_vls128/DERIVED_velodyne_vls128_from_bag.pcap|--velodyne-model VLS128 --ros-azimuth"
  "rust_vlp16|velodyne|velodyne-calibration-ros-drivers/VLP16db.yaml|rust-lidar-utils/velodyne_vlp16.pcap|--velodyne-model VLP16"
  "rust_hdl32e|velodyne|velodyne-calibration-ros-drivers/32db.yaml|rust-lidar-utils/velodyne_vlp32.pcap|--velodyne-model HDL32E"
  "hesai_pandar40p|hesai|nebula/hesai_pandar40p/Pandar40P.csv|nebula/hesai_pandar40p/DERIVED_hesai_pandar40p_from_bag.pcap|--hesai-model Pandar40P"
  "hesai_pandar64|hesai|nebula/hesai_pandar64/Pandar64.csv|nebula/hesai_pandar64/DERIVED_hesai_pandar64_from_bag.pcap|--hesai-model Pandar64"
  "hesai_pandarqt64|hesai|nebula/hesai_pandarqt64/PandarQT64.csv|nebula/hesai_pandarqt64/DERIVED_hesai_pandarqt64_from_bag.pcap|--hesai-model PandarQT64"
  "hesai_pandarqt128|hesai|nebula/hesai_pandarqt128/PandarQT128.csv|nebula/hesai_pandarqt128/DERIVED_hesai_pandarqt128_from_bag.pcap|--hesai-model PandarQT128"
  "hesai_pandarxt16|hesai|nebula/hesai_pandarxt16/PandarXT16.csv|nebula/hesai_pandarxt16/DERIVED_hesai_pandarxt16_from_bag.pcap|--hesai-model PandarXT16"
  "hesai_pandarxt32|hesai|nebula/hesai_pandarxt32/PandarXT32.csv|nebula/hesai_pandarxt32/DERIVED_hesai_pandarxt32_from_bag.pcap|--hesai-model PandarXT32"
  "hesai_pandarxt32m|hesai|nebula/hesai_pandarxt32m/PandarXT32M.csv|nebula/hesai_pandarxt32m/DERIVED_hesai_pandarxt32m_from_bag.pcap|--hesai-model PandarXT32M"
  "ouster_os1_32|ouster|ouster-sdk/OS-1-32-G_v2.1.1_1024x10.json|ouster-sdk/OS-1-32-G_v2.1.1_1024x10.pcap|"
  "ouster_os0_128|ouster|ouster-sdk/OS-0-128-U1_v2.3.0_1024x10.json|ouster-sdk/OS-0-128-U1_v2.3.0_1024x10.pcap|"
  "ouster_os2_32|ouster|ouster-sdk/OS-2-32-U0_v2.0.0_1024x10.json|ouster-sdk/OS-2-32-U0_v2.0.0_1024x10.pcap|"
  "rust_ouster|ouster|rust-lidar-utils/ouster_example.json|rust-lidar-utils/ouster_example.pcap|"
)
for c in "${cases[@]}"; do
  IFS='|' read -r name family meta pcap extra <<<"$c"
  if [ ! -f "$data/$pcap" ]; then
    echo "decode $name: no capture $data/$pcap" >&2
    fail=1
    continue
  fi
  # shellcheck disable=SC2086
  for arch in amd64 arm64; do
    out=$work/$name.$arch
    mkdir -p "$out"
    if [ $arch = amd64 ]; then runner=(); bin=$amd; else runner=("$qemu" -L "$sysroot"); bin=$arm; fi
    "${runner[@]}" "$bin/tools/decode/roadside-decode" --family "$family" --metadata "$data/$meta" --pcap "$data/$pcap" \
      --out "$out" $extra >"$work/$name.$arch.log" 2>&1 || { echo "decode $name on $arch failed:"; cat "$work/$name.$arch.log"; fail=1; }
  done
  a=$(digest_dir "$work/$name.amd64") b=$(digest_dir "$work/$name.arm64")
  n=$(find "$work/$name.amd64" -type f | wc -l)
  if [ "$a" = "$b" ]; then
    echo "decode $name: $n frames, x86-64 $a, arm64 $b: same"
    same=$((same + 1))
  else
    echo "decode $name: $n frames, x86-64 $a, arm64 $b: DIFFERENT"
    fail=1
  fi
  rm -rf "$work/$name.amd64" "$work/$name.arm64"
done

# Cyclone DDS on loopback without multicast for both runs: qemu-user does not
# emulate IP_MULTICAST_IF (the outputs digested do not depend on DDS).
export CYCLONEDDS_URI=file://$PWD/tools/arm64/cyclonedds-unicast.xml
bench=(--digest --frames "$frames" --warmup 5 --repeat 1 --distinct 10 --pcl-frames 0)
"$amd/tools/bench/roadside-bench" "${bench[@]}" --domain 91 --json "$work/amd64.json" >/dev/null 2>"$work/bench.amd64.log" ||
  { cat "$work/bench.amd64.log"; exit 1; }
"$qemu" -L "$sysroot" "$arm/tools/bench/roadside-bench" "${bench[@]}" --domain 92 --json "$work/arm64.json" >/dev/null \
  2>"$work/bench.arm64.log" || { cat "$work/bench.arm64.log"; exit 1; }
# The x86-64 build once more with glibc's FMA/AVX variants of libm switched
# off (GLIBC_TUNABLES): where that alone changes a digest, the stage's output
# depends on libm's last bits (expf, logf, sinf, atan2, ...), which glibc
# computes with other instruction sequences on each ISA.
GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4,-AVX "$amd/tools/bench/roadside-bench" "${bench[@]}" --domain 91 \
  --json "$work/amd64-nofma.json" >/dev/null 2>"$work/bench.amd64.log" || { cat "$work/bench.amd64.log"; exit 1; }
python3 - "$work/amd64.json" "$work/arm64.json" "$work/amd64-nofma.json" "$frames" <<'EOF' || fail=1
import json, sys
def digests(path):
    j = json.load(open(path))
    return {s["name"]: s["output_digest"] for s in j["scenarios"]}
a, b, c = digests(sys.argv[1]), digests(sys.argv[2]), digests(sys.argv[3])
bad = 0
for name in sorted(a):
    if a[name] == b.get(name):
        verdict = f"same (x86-64 without libm's FMA variants: {c.get(name)})"
    elif a[name] != c.get(name):
        verdict = f"different: libm (x86-64 without libm's FMA variants gives {c.get(name)})"
    else:
        verdict = "DIFFERENT (not explained by libm)"
        bad += 1
    print(f"stages {name}: {int(sys.argv[4]) + 5} frames, x86-64 {a[name]}, arm64 {b.get(name)}: {verdict}")
same = sum(1 for name in a if a[name] == b.get(name))
print(f"stages: {same} of {len(a)} scenarios the same on x86-64 and arm64, {len(a) - same - bad} different by libm, {bad} not explained")
sys.exit(1 if bad or not a else 0)
EOF
if [ $fail -ne 0 ]; then
  echo "compare-digests: x86-64 and arm64 outputs differ (or a case failed)"
  exit 1
fi
echo "compare-digests: $same captures decode the same on x86-64 and arm64; no stage differs but by libm"
