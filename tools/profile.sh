#!/usr/bin/env bash
# Where the time goes, per stage, in repeatable instruction counts.
#
#   tools/profile.sh [SCENARIO] [FRAMES]        e.g. tools/profile.sh S2 50
#
# Runs roadside-bench (release build) under valgrind --tool=callgrind with
# collection switched on only inside the measured loop (run_stages), so frame
# generation and the PCL comparison are not counted, then prints
#   1. the inclusive cost of each stage entry point (Preprocessor::process,
#      Tracker::step and its parts, Georeferencer::apply, dds_write), and
#   2. the top functions by exclusive cost.
# Instruction counts (Ir) do not depend on the load of the machine, unlike
# wall time; compare them between commits. Set PERF=1 to record with
# `perf record -g` instead (wall-clock samples; needs perf_event_paranoid <= 1).
set -euo pipefail
scenario=${1:-S2}
frames=${2:-50}
root=$(cd "$(dirname "$0")/.." && pwd)
bench=${BENCH:-$root/build/release/tools/bench/roadside-bench}
out=${OUT:-/tmp/roadside-profile-$scenario}
[[ -x $bench ]] || { echo "build first: cmake --build --preset release --target roadside-bench" >&2; exit 1; }
args=(--scenario "$scenario" --frames "$frames" --warmup 10 --repeat 1 --pcl-frames 0 --distinct 30)

if [[ ${PERF:-0} == 1 ]]; then
  perf record -g -o "$out.perf.data" -- "$bench" "${args[@]}" >/dev/null
  perf report -i "$out.perf.data" --no-children --percent-limit 1.5 --stdio | head -60
  exit 0
fi

valgrind --tool=callgrind --callgrind-out-file="$out.callgrind" --collect-atstart=no \
  --toggle-collect='*run_stages*' "$bench" "${args[@]}" >/dev/null 2>"$out.valgrind.log"
echo "== $scenario, $frames measured frames (+10 warm-up): inclusive instructions per stage"
callgrind_annotate --inclusive=yes "$out.callgrind" 2>/dev/null |
  grep -E "Preprocessor::process|VoxelGrid::filter|Tracker::step|Detector::detect|EuclideanClusterer::cluster|fit_lshape|Detector::fit|HungarianSolver|Georeferencer::apply|DdsPublisher::publish_objects|dds_write |PROGRAM TOTALS" |
  grep -v "^--" | head -20
echo
echo "== top functions, exclusive"
callgrind_annotate "$out.callgrind" 2>/dev/null | sed -n '/^Ir/,$p' | head -28
echo
echo "(full data: callgrind_annotate $out.callgrind, or kcachegrind)"
