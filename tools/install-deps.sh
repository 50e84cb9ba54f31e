#!/usr/bin/env bash
# Installs every Debian 12 package that building, testing and benchmarking need.
# Idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libsystemd-dev catch2
  libpcap-dev nlohmann-json3-dev libgeographiclib-dev libcli11-dev
  libbenchmark-dev libcairo2-dev libpcl-dev
  chromium
  clang libfuzzer-14-dev libclang-rt-14-dev clang-format-14 clang-tidy-14
  openssl systemd strace
  python3 python3-yaml
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
