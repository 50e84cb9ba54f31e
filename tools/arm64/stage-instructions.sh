#!/usr/bin/env bash
# Instructions per frame of each stage, x86-64 and arm64, on a benchmark scenario.
#
#   tools/arm64/stage-instructions.sh AMD64_BUILD ARM64_BUILD SYSROOT [SCENARIO] [FRAMES]
#
# Each build runs roadside-bench over FRAMES frames (no warm-up, one distinct
# frame), and the instructions executed in the functions compiled from each
# stage's source folder (src/preprocess, src/detect, src/track, src/geo,
# src/dds; exclusive: the libraries they call are not counted) are divided by
# FRAMES. Counted
#   x86-64: by valgrind --tool=callgrind (exclusive Ir per function and file);
#   arm64:  by qemu-aarch64 executing one instruction per translation block and
#           logging each one inside those functions' address ranges
#           (-singlestep -d exec,nochain -dfilter, from aarch64-linux-gnu-nm -l).
set -euo pipefail
cd "$(dirname "$0")/../.."
amd=$1 arm=$2 sysroot=$3 scenario=${4:-S2} frames=${5:-3}
qemu=$(command -v qemu-aarch64-static || command -v qemu-aarch64)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Cyclone DDS on loopback without multicast (qemu-user has no IP_MULTICAST_IF).
export CYCLONEDDS_URI=file://$PWD/tools/arm64/cyclonedds-unicast.xml
python3 - "$amd" "$arm" "$sysroot" "$qemu" "$scenario" "$frames" "$work" <<'EOF'
import collections, os, re, subprocess, sys
amd, arm, sysroot, qemu, scenario, frames, work = sys.argv[1:]
frames = int(frames)
args = ["--scenario", scenario, "--frames", str(frames), "--warmup", "0", "--repeat", "1", "--pcl-frames", "0", "--distinct", "1"]
stages = ("preprocess", "detect", "track", "geo", "dds")

def folder(path):
    m = re.search(r"src/(\w+)/", path)
    return m.group(1) if m and m.group(1) in stages else None

# x86-64: callgrind's exclusive cost per file:function of the program.
out = f"{work}/cg"
subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                f"{amd}/tools/bench/roadside-bench", *args, "--domain", "93"],
               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
ann = subprocess.run(["callgrind_annotate", "--threshold=100", out], capture_output=True, text=True).stdout
x86 = collections.Counter()
for line in ann.splitlines():
    m = re.match(r"\s*([\d,]+)\s+\([^)]*\)\s+(\S.*?):(.*?)(?:\s+\[(.*)\])?\s*$", line)
    if m and (m.group(4) or "").endswith("roadside-bench") and folder(m.group(2)):
        x86[folder(m.group(2))] += int(m.group(1).replace(",", ""))

# arm64: the stage functions' address ranges (qemu-user loads the program at 0x5500000000).
prog = f"{arm}/tools/bench/roadside-bench"
nm = subprocess.run(["aarch64-linux-gnu-nm", "-l", "-S", "--defined-only", prog], capture_output=True, text=True).stdout
ranges, stage_of = [], {}
for line in nm.splitlines():
    if "\t" not in line: continue
    head, path = line.split("\t", 1)
    f = head.split()
    if len(f) != 4 or folder(path) is None or int(f[1], 16) == 0: continue
    ranges.append(f"0x{int(f[0], 16) + 0x5500000000:x}+0x{int(f[1], 16):x}")
    stage_of[f[3]] = folder(path)
fifo = f"{work}/fifo"
os.mkfifo(fifo)
p = subprocess.Popen([qemu, "-L", sysroot, "-singlestep", "-d", "exec,nochain", "-dfilter", ",".join(ranges), "-D", fifo,
                      prog, *args, "--domain", "94"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
per_symbol = collections.Counter()
with open(fifo, "rb", buffering=1 << 20) as log:
    for line in log:  # "Trace N: HOST [CS_BASE/PC/FLAGS/CFLAGS] SYMBOL"
        if line.startswith(b"Trace"):
            per_symbol[line.rsplit(b"] ", 1)[-1].strip().decode()] += 1
p.wait()
a64 = collections.Counter()
for s, k in per_symbol.items():
    a64[stage_of.get(s, "other")] += k

print(f"{scenario}: instructions per frame in each stage's own functions ({frames} frames, no warm-up)")
print(f"{'source folder':<16} {'x86-64':>12} {'arm64':>12} {'arm64/x86':>9}")
for st in stages:
    x, y = x86[st] / frames, a64[st] / frames
    print(f"src/{st:<12} {x:>12,.0f} {y:>12,.0f} {y / x if x else float('nan'):>9.2f}")
tx, ty = sum(x86.values()) / frames, sum(a64[s] for s in stages) / frames
print(f"{'total':<16} {tx:>12,.0f} {ty:>12,.0f} {ty / tx if tx else float('nan'):>9.2f}")
EOF
