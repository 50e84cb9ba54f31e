#!/usr/bin/env bash
# Instructions per frame of each stage, x86-64 and arm64, on a benchmark scenario.
#
#   tools/arm64/stage-instructions.sh AMD64_BUILD ARM64_BUILD SYSROOT [SCENARIO] [FRAMES]
#
# Each build runs roadside-bench twice, with 5 and with 5 + FRAMES measured
# frames (the same warm-up and frames); the difference of the two counts,
# divided by FRAMES, is the cost of one frame, free of start-up, frame
# generation and warm-up. Instructions are counted
#   x86-64: by valgrind --tool=callgrind (exclusive Ir per function);
#   arm64:  by qemu-aarch64 executing one instruction per translation block
#           (-singlestep -d exec,nochain: one log line per instruction), per
#           function symbol of the program; the shared libraries' instructions
#           are counted by library.
# Functions go to the stage of the source folder they are compiled from
# (src/preprocess, src/detect, src/track, ...); libm, libc and Cyclone DDS are
# shown apart.
set -euo pipefail
cd "$(dirname "$0")/../.."
amd=$1 arm=$2 sysroot=$3 scenario=${4:-S2} frames=${5:-10}
qemu=$(command -v qemu-aarch64-static || command -v qemu-aarch64)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "instruction counting: $scenario, $frames frames" >&2
python3 - "$amd" "$arm" "$sysroot" "$qemu" "$scenario" "$frames" "$work" <<'EOF'
import collections, os, re, subprocess, sys
amd, arm, sysroot, qemu, scenario, frames, work = sys.argv[1:]
frames = int(frames)
args = ["--scenario", scenario, "--warmup", "3", "--repeat", "1", "--pcl-frames", "0", "--distinct", "8"]

SHARED = "shared libraries (libm, libc, libstdc++, Cyclone DDS)"

def stage_of(path, lib=""):
    if lib and not lib.endswith("roadside-bench"): return SHARED
    m = re.search(r"src/(\w+)/", path)
    if m: return "src/" + m.group(1)
    if "tools/bench" in path: return "benchmark harness (tools/bench)"
    return "other (headers of libraries, unknown file)"

def amd64(n):
    out = f"{work}/cg.{n}"
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                    f"{amd}/tools/bench/roadside-bench", *args, "--frames", str(n), "--domain", "93"],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    ann = subprocess.run(["callgrind_annotate", "--threshold=100", out], capture_output=True, text=True).stdout
    c = collections.Counter()
    for line in ann.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\([^)]*\)\s+(.*?):(.*?)(?:\s+\[(.*)\])?\s*$", line)
        if m:
            c[stage_of(m.group(2), m.group(4))] += int(m.group(1).replace(",", ""))
    return c

def arm64_symbols():
    # Symbol -> source file, from the program's debug information.
    nm = subprocess.run(["aarch64-linux-gnu-nm", "-l", "--defined-only", f"{arm}/tools/bench/roadside-bench"],
                        capture_output=True, text=True).stdout
    files = {}
    for line in nm.splitlines():
        f = line.split(None, 3)
        if len(f) >= 3:
            name = f[2].split("\t")[0]
            files[name] = line.split("\t")[1] if "\t" in line else ""
    return files

def arm64(n, files):
    fifo = f"{work}/fifo.{n}"
    os.mkfifo(fifo)
    p = subprocess.Popen([qemu, "-L", sysroot, "-singlestep", "-d", "exec,nochain", "-D", fifo,
                          f"{arm}/tools/bench/roadside-bench", *args, "--frames", str(n), "--domain", "94"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # "Trace N: HOSTPTR [CS_BASE/PC/FLAGS/CFLAGS] SYMBOL": count by symbol; the
    # shared libraries' code has no symbol here: counted by its mapping.
    sym = collections.Counter()
    nosym = collections.Counter()
    with open(fifo, "rb", buffering=1 << 20) as f:
        for line in f:
            if not line.startswith(b"Trace"): continue
            i = line.rfind(b"] ")
            s = line[i + 2:].strip() if i >= 0 else b""
            if s:
                sym[s] += 1
            else:
                j = line.find(b"/")
                nosym[int(line[j + 1:line.find(b"/", j + 1)], 16) >> 24] += 1
    p.wait()
    c = collections.Counter()
    for s, k in sym.items():
        c[stage_of(files.get(s.decode(), ""))] += k
    for page, k in nosym.items():
        c[SHARED] += k
    return c

a1, a2 = amd64(5), amd64(5 + frames)
files = arm64_symbols()
r1, r2 = arm64(5, files), arm64(5 + frames, files)
keys = sorted(set(a2) | set(r2), key=lambda k: -(a2[k] - a1[k]))
print(f"{scenario}: instructions per frame (difference of {5 + frames} and 5 measured frames, / {frames})")
print(f"{'stage (source folder)':<52} {'x86-64':>12} {'arm64':>12} {'arm64/x86':>9}")
ta = tr = 0
for k in keys:
    x = (a2[k] - a1[k]) / frames
    y = (r2[k] - r1[k]) / frames
    ta += x; tr += y
    if abs(x) < 1000 and abs(y) < 1000: continue
    print(f"{k:<52} {x:>12,.0f} {y:>12,.0f} {y / x if x else float('nan'):>9.2f}")
print(f"{'total':<52} {ta:>12,.0f} {tr:>12,.0f} {tr / ta if ta else float('nan'):>9.2f}")
EOF
