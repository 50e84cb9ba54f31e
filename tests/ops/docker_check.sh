#!/usr/bin/env bash
# docker_check.sh
#
# No Docker engine runs on the development machines, so the image is not built
# here. This checks what can be checked without one: the Dockerfile's stages
# and base images, that every script it runs exists and is the one the tests
# and CI run (so a green CI exercises the image's steps), that its cmake preset
# exists, and that compose uses host networking and a real stage.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
df=$root/docker/Dockerfile
compose=$root/docker/compose.yaml
status=0
fail() { echo "FAIL: $*"; status=1; }

grep -q '^ARG DEBIAN_IMAGE=debian:12$' "$df" || fail "build stage is not Debian 12"
grep -q '^ARG RUNTIME_IMAGE=debian:12-slim$' "$df" || fail "runtime stage is not Debian 12 slim"
stages=$(sed -nE 's/^FROM .* AS ([a-z]+)$/\1/p' "$df" | tr '\n' ' ')
[ "$stages" = "build deb cross crossdeb runtime " ] || fail "stages are '$stages'"
echo "stages: $stages"

# Scripts run by the image, and who else runs them.
# (Comment lines and messages do not count: only commands.)
for script in $(grep -vE '^\s*#' "$df" | grep -oE 'tools/[a-z/_-]+\.sh' | sort -u); do
  [ -x "$root/$script" ] || { fail "$script (run by the Dockerfile) is missing or not executable"; continue; }
  users=""
  for f in "$root/tools/test.sh" "$root/.ci/run" "$root"/tests/ops/*.sh; do
    if grep -vE '^\s*#|echo|fail ' "$f" | grep -qF "$(basename "$script")"; then users+="${f#$root/} "; fi
  done
  [ -n "$users" ] || fail "$script is run by the Dockerfile but by no test or CI script"
  echo "$script: also run by $users"
done
for preset in $(grep -oE 'cmake --preset [a-z]+' "$df" | awk '{print $3}' | sort -u); do
  grep -q "\"name\": \"$preset\"" "$root/CMakePresets.json" || fail "preset $preset does not exist"
done
for src in $(sed -nE 's/^COPY ([^-][^ ]*) .*/\1/p' "$df"); do
  [ "$src" = . ] || [ -e "$root/$src" ] || fail "COPY source $src does not exist"
done
grep -q '^ENTRYPOINT \["/usr/bin/roadside-tracker"\]' "$df" || fail "entrypoint is not the daemon"
grep -q 'roadside-tracker.yaml' "$df" || fail "no default config in CMD"

grep -qE '^\s+network_mode: host$' "$compose" || fail "compose does not use host networking"
grep -qE '^\s+dockerfile: docker/Dockerfile$' "$compose" || fail "compose builds another Dockerfile"
target=$(sed -nE 's/^\s+target: ([a-z]+)$/\1/p' "$compose")
grep -q " AS $target\$" "$df" || fail "compose target '$target' is not a stage"

if command -v docker >/dev/null && docker info >/dev/null 2>&1; then
  echo "a Docker engine is reachable: build with the docker buildx commands of docs/operations.md"
else
  echo "no Docker engine here: the image was not built (checked statically)"
fi
exit $status
