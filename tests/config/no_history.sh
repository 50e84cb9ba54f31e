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
# Whole words, any case. The rule "a change that ... is not kept" is a rule,
# not history, so "not kept" is not in the list; a lone "session" is code
# (Catch::Session), so only its narrating forms are.
words='\b((this|last|previous|next|earlier|each|every|a|one) session|sessions|subagents?|helper-[0-9]+|we tried|was tried|tried and|previously|lab notebook|this round|the agent)\b'
self=tests/config/no_history.sh
hits=$(git ls-files -z | grep -zv -e '\.pcap$' -e '\.bin$' -e "^$self\$" |
       xargs -0 grep -I -n -i -E "$words" -- 2>/dev/null || true)
if [ -n "$hits" ]; then
  echo "FAIL: tracked files narrate the history of the work (it belongs to git):"
  echo "$hits"
  exit 1
fi
echo "ok: $(git ls-files | wc -l) tracked files, none narrates the history of the work"
