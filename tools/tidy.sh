#!/usr/bin/env bash
# clang-tidy (clang-tidy-14, from Debian) with the repository's .clang-tidy on
# the C++ sources of src/ and tools/, with the compile database of a build
# (CMAKE_EXPORT_COMPILE_COMMANDS is on in every preset). Every finding is an
# error (WarningsAsErrors in .clang-tidy); exit 1 on any.
#   tools/tidy.sh [BUILD_DIR] [JOBS]      # default build/release, 2 jobs
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${1:-build/release}
jobs=${2:-2}
db=$build/compile_commands.json
[ -f "$db" ] || { echo "tidy: no $db (configure the build first: cmake --preset release)" >&2; exit 2; }
command -v run-clang-tidy-14 >/dev/null || { echo "tidy: run-clang-tidy-14 not found (tools/install-deps.sh installs clang-tidy-14)" >&2; exit 2; }
start=$(date +%s)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# The sources' own headers are checked where they are included; generated
# code (the IDL's C types, the embedded configuration) is not.
status=0
run-clang-tidy-14 -quiet -p "$build" -j "$jobs" -clang-tidy-binary clang-tidy-14 \
  -header-filter="^$root/(src|tools)/.*\.hpp$" \
  "^$root/(src|tools)/.*\.cpp$" > "$log" 2>&1 || status=1
# run-clang-tidy prints each file's command line (in colour) and the findings,
# a header's once per file that includes it: print each finding once.
sed -i 's/\x1b\[[0-9;]*m//g' "$log"
grep -E '(warning|error): ' "$log" | sort -u || true
files=$(grep -c -E '^clang-tidy-14 ' "$log" || true)
echo "tidy: $files files in $(( $(date +%s) - start )) s with $jobs jobs: $([ $status = 0 ] && echo 'no finding' || echo 'FAILED')"
exit $status
