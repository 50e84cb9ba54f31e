#!/usr/bin/env bash
# Regenerates the configuration reference in docs/configuration.md from the config schema
# (roadside-tracker --config-reference). A test checks that they agree.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/src/daemon/roadside-tracker}
table=$(mktemp)
"$bin" --config-reference > "$table"
python3 - "$table" <<'PY'
import sys, re
table = open(sys.argv[1]).read()
readme = open("docs/configuration.md").read()
begin, end = "<!-- config-reference:begin -->\n", "<!-- config-reference:end -->"
i, j = readme.index(begin) + len(begin), readme.index(end)
open("docs/configuration.md", "w").write(readme[:i] + table + readme[j:])
PY
rm -f "$table"
echo "docs/configuration.md: configuration reference updated"
