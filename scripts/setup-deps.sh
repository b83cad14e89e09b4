#!/usr/bin/env bash
# Installs the exact Debian 12 packages fourpop builds, tests and runs with. Idempotent: quiet and
# quick when everything is already there. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libeigen3-dev libsqlite3-dev sqlite3 libspdlog-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libhdf5-dev libpng-dev libcairo2-dev fonts-dejavu-core
  yamllint python3-yaml shellcheck openssl systemd clang-format jq
)
# Optional: clang-14 with libFuzzer for scripts/fuzz.sh (the test suite does not need it).
if [ "${FOURPOP_FUZZ_DEPS:-0}" = 1 ]; then packages+=(clang-14 libclang-rt-14-dev); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
