#!/usr/bin/env bash
# Formats the tracked C/C++ sources with the repository's .clang-format
# (clang-format-14, from Debian), in place.
#   tools/format.sh           # reformat every tracked source file
#   tools/format.sh --check   # change nothing; print what differs and exit 1 if anything does
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=${CLANG_FORMAT:-clang-format-14}
command -v "$fmt" >/dev/null || { echo "format: $fmt not found (tools/install-deps.sh installs it)" >&2; exit 2; }
mapfile -d '' files < <(git ls-files -z -- '*.c' '*.h' '*.cpp' '*.hpp')
if [ "${1:-}" = --check ]; then
  if ! "$fmt" --dry-run -Werror "${files[@]}"; then
    echo "format: the files above differ from .clang-format; tools/format.sh reformats them" >&2
    exit 1
  fi
  echo "format: ${#files[@]} files match .clang-format"
else
  "$fmt" -i "${files[@]}"
  echo "format: ${#files[@]} files formatted"
fi
