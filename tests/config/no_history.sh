#!/usr/bin/env bash
# The tracked text files describe the project as it is; its history lives in
# git. Fails on any line that narrates how the work was done (the vocabulary
# below), naming the file and line.
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "SKIPPED: not a git checkout (the tracked files are not known)"
  exit 77
fi
# Whole words, any case, written with a bracket in each so that this file
# does not match itself. The rule "a change that ... is not kept" is a rule,
# not history, so it is not in the list.
words='\b((this|last|previous|next|earlier|each|every|a|one) sess[i]on|sess[i]ons|sub[a]gents?|h[e]lper-[0-9]+|we [t]ried|was [t]ried|[t]ried and|previ[o]usly|lab n[o]tebook|this r[o]und|the [a]gents?)\b'
hits=$(git ls-files -z | grep -zv -e '\.pcap$' -e '\.bin$' |
       xargs -0 grep -I -n -i -E "$words" -- 2>/dev/null || true)
if [ -n "$hits" ]; then
  echo "FAIL: tracked files narrate the history of the work (it belongs to git):"
  echo "$hits"
  exit 1
fi
echo "ok: $(git ls-files | wc -l) tracked files, none narrates the history of the work"
