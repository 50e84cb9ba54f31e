#!/usr/bin/env bash
# syscall_filter_check.sh UNIT SECONDS -- COMMAND [ARGS...]
#
# The equivalent of running COMMAND under the unit's seccomp filter (no systemd
# PID 1 is needed): COMMAND runs under `strace -f` for SECONDS (SIGHUP at half
# time, then SIGTERM, as systemd's reload and stop do), and every system call
# it or any of its threads made is checked against the set the unit allows:
# the union of its allow-list SystemCallFilter= lines minus its `~` lines, each
# group expanded with `systemd-analyze syscall-filter`. Also checked against
# the unit, from the same trace: socket address families
# (RestrictAddressFamilies=), no writable+executable or newly executable
# mappings (MemoryDenyWriteExecute=), no /proc files outside /proc/<pid>
# (ProcSubset=pid).
# Exits non-zero naming every violation; prints the calls made, with counts.
# Env: EXPECT_EXIT (default 0) is COMMAND's expected exit status after SIGTERM;
# KEEP_TRACE=DIR keeps the trace.
# TRACE_EXE=NAME: COMMAND is a harness (e.g. an end-to-end test binary) that
# starts the program NAME itself; only the calls of NAME's processes from their
# execve on (where systemd installs the filter), and of every thread or child
# they create, are checked, and no signals are sent (SECONDS is then unused:
# the harness runs to its end).
set -euo pipefail
unit=${1:?unit}; seconds=${2:?seconds}; shift 2
[ "${1:-}" = "--" ] && shift
[ $# -ge 1 ] || { echo "usage: $0 UNIT SECONDS -- COMMAND..."; exit 2; }
for tool in strace systemd-analyze; do
  command -v $tool >/dev/null || { echo "SKIP: $tool is not installed (tools/install-deps.sh)"; exit 77; }
done

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --- the allowed set ---------------------------------------------------------
# `systemd-analyze syscall-filter @group` lists calls and nested @groups.
expand() {  # expand NAME... -> one call a line, groups resolved recursively
  local item
  for item in "$@"; do
    if [[ $item == @* ]]; then
      local members
      members=$(systemd-analyze syscall-filter "$item" | awk 'NR > 1 && $1 !~ /^#/ {print $1}')
      # shellcheck disable=SC2086
      expand $members
    else
      echo "$item"
    fi
  done
}
: > "$tmp/allow"; : > "$tmp/deny"
while IFS= read -r value; do
  value=${value%%#*}
  if [[ $value == ~* ]]; then
    # shellcheck disable=SC2086
    expand ${value#\~} >> "$tmp/deny"
  elif [ -n "$value" ]; then
    # shellcheck disable=SC2086
    expand $value >> "$tmp/allow"
  fi
done < <(sed -n 's/^SystemCallFilter=//p' "$unit")
[ -s "$tmp/allow" ] || { echo "FAIL: $unit has no allow-list SystemCallFilter="; exit 1; }
sort -u "$tmp/allow" > "$tmp/allow.s"; sort -u "$tmp/deny" > "$tmp/deny.s"
comm -23 "$tmp/allow.s" "$tmp/deny.s" > "$tmp/allowed"
echo "filter: $(wc -l < "$tmp/allowed") calls allowed ($(wc -l < "$tmp/allow.s") listed, $(wc -l < "$tmp/deny.s") denied)"

# --- the run -----------------------------------------------------------------
strace -f -qq -o "$tmp/trace" -- "$@" > "$tmp/stdout" 2> "$tmp/stderr" &
tracer=$!
child=""
for _ in $(seq 50); do
  child=$(ps -o pid= --ppid "$tracer" | tr -d " " | head -1 || true)
  [ -n "$child" ] && break
  sleep 0.1
done
half=$(awk -v s="$seconds" 'BEGIN { print s / 2 }')
if [ -n "${TRACE_EXE:-}" ]; then
  :  # the harness drives its daemons
elif [ -n "$child" ]; then
  sleep "$half"; kill -HUP "$child" 2>/dev/null || true
  sleep "$half"; kill -TERM "$child" 2>/dev/null || true
elif kill -0 "$tracer" 2>/dev/null; then
  kill "$tracer"; echo "FAIL: strace runs but its child cannot be found"; exit 1
fi  # else it ended already: its exit status is checked below
set +e; wait "$tracer"; rc=$?; set -e
[ -n "${KEEP_TRACE:-}" ] && mkdir -p "$KEEP_TRACE" && cp "$tmp/trace" "$tmp/stderr" "$KEEP_TRACE/"
status=0
if [ "$rc" -ne "${EXPECT_EXIT:-0}" ]; then
  echo "FAIL: the command exited $rc, expected ${EXPECT_EXIT:-0}; its stderr ends:"
  tail -20 "$tmp/stderr"; status=1
fi

# --- only NAME's processes ---------------------------------------------------------
if [ -n "${TRACE_EXE:-}" ]; then
  # Pass 1: PIDs that exec'd NAME (and when), and the clone/fork tree. Pass 2:
  # keep the lines of those PIDs after their execve and of all their descendants.
  awk -v exe="$TRACE_EXE" '
    function name_of(line) { if (match(line, /^[0-9]+ +<\.\.\. [a-z_0-9]+ resumed>/)) { split(substr(line, RSTART, RLENGTH), w, " "); return w[3] }
                             if (match(line, /^[0-9]+ +[a-z_0-9]+\(/)) { split(substr(line, RSTART, RLENGTH - 1), w, " "); return w[2] }
                             return "" }
    function result(line) { if (match(line, /= [0-9]+( <[^>]*>)?$/)) { split(substr(line, RSTART + 2), r, " "); return r[1] + 0 } return -1 }
    FNR == NR {
      pid = $1 + 0; n = name_of($0)
      if (n == "execve" && index($0, "execve(") && $0 ~ ("/" exe "\"")) pending[pid] = FNR
      if (n == "execve" && (pid in pending) && $0 ~ /= 0$/) { exec_line[pid] = FNR; delete pending[pid] }
      if (n ~ /^(clone|clone3|fork|vfork)$/ && result($0) > 0) parent[result($0)] = pid
      next
    }
    {
      pid = $1 + 0
      if (!(pid in keep)) {
        keep[pid] = 0
        for (p = pid; p != ""; p = (p in parent) ? parent[p] : "") if (p in exec_line) { keep[pid] = 1; root[pid] = p; break }
      }
      if (keep[pid] && (pid != root[pid] || FNR >= exec_line[pid])) print
    }
    END { for (p in exec_line) runs++; printf "%d run(s) of %s traced\n", runs, exe > "/dev/stderr" }
  ' "$tmp/trace" "$tmp/trace" > "$tmp/trace.exe" 2> "$tmp/runs"
  cat "$tmp/runs"
  if grep -q '^0 run' "$tmp/runs"; then echo "FAIL: the harness never ran $TRACE_EXE"; status=1; fi
  mv "$tmp/trace.exe" "$tmp/trace"
  [ -n "${KEEP_TRACE:-}" ] && cp "$tmp/trace" "$KEEP_TRACE/trace.checked"
fi

# --- the calls made ------------------------------------------------------------
# Lines are "PID name(args) = ret" or "PID <... name resumed> ...".
sed -nE 's/^[0-9]+ +([a-z_0-9]+)\(.*/\1/p; s/^[0-9]+ +<\.\.\. ([a-z_0-9]+) resumed>.*/\1/p' "$tmp/trace" \
  | sort | uniq -c | awk '{print $2, $1}' | sort > "$tmp/made"
echo "calls made: $(wc -l < "$tmp/made") distinct"
awk '{printf "  %-24s %s\n", $1, $2}' "$tmp/made"
cut -d' ' -f1 "$tmp/made" | comm -23 - "$tmp/allowed" > "$tmp/outside"
if [ -s "$tmp/outside" ]; then
  echo "FAIL: calls the filter would refuse (EPERM): $(tr '\n' ' ' < "$tmp/outside")"
  status=1
else
  echo "every call is allowed by the filter"
fi

# --- address families ----------------------------------------------------------
families=$(sed -n 's/^RestrictAddressFamilies=//p' "$unit" | tr ' ' '\n' | sort -u)
used=$(sed -nE 's/^[0-9]+ +socket\((AF_[A-Z0-9]+),.*/\1/p' "$tmp/trace" | sort -u)
for f in $used; do
  if ! grep -qx "$f" <<< "$families"; then
    echo "FAIL: socket($f) is outside RestrictAddressFamilies"; status=1
  fi
done
echo "socket families used: $(echo $used)"

# --- W^X and /proc ---------------------------------------------------------------
if grep -E '^[0-9]+ +(mmap|mmap2)\(.*PROT_WRITE\|PROT_EXEC' "$tmp/trace" | grep -v '= -1' > "$tmp/wx"; then
  echo "FAIL: writable+executable mappings (MemoryDenyWriteExecute):"; head -5 "$tmp/wx"; status=1
fi
if grep -E '^[0-9]+ +(mprotect|pkey_mprotect)\(.*PROT_EXEC' "$tmp/trace" > "$tmp/mx"; then
  echo "FAIL: mprotect to executable (MemoryDenyWriteExecute):"; head -5 "$tmp/mx"; status=1
fi
# Known and harmless: Cyclone DDS reads /proc/net/wireless to rank wireless
# interfaces below wired ones. Under ProcSubset=pid it is absent, as on any
# host without wireless extensions, and Cyclone then ranks all as wired: name
# the interface in the Cyclone config on a node with Wi-Fi (README).
# Also known and harmless: glibc's malloc reads /proc/sys/vm/overcommit_memory
# the first time it shrinks a thread's heap (check_may_shrink_heap); when the
# file is hidden it takes the mode as not strict (2) and decommits with
# MADV_DONTNEED, as it does on most hosts anyway.
if grep -E '"/proc/[^"]*"' "$tmp/trace" | grep -vE '"/proc/(self|thread-self|[0-9]+)(/|")' \
     | grep -v '"/proc/net/wireless"' | grep -v '"/proc/sys/vm/overcommit_memory"' | grep -v 'ENOENT' > "$tmp/proc"; then
  echo "FAIL: /proc files outside /proc/<pid> (hidden by ProcSubset=pid):"; head -5 "$tmp/proc"; status=1
fi
exit $status
