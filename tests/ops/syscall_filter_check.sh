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
if [ -n "$child" ]; then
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
if grep -E '"/proc/[^"]*"' "$tmp/trace" | grep -vE '"/proc/(self|thread-self|[0-9]+)(/|")' \
     | grep -v 'ENOENT' > "$tmp/proc"; then
  echo "FAIL: /proc files outside /proc/<pid> (hidden by ProcSubset=pid):"; head -5 "$tmp/proc"; status=1
fi
exit $status
