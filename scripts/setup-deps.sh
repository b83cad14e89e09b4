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

# The single-node Slurm cluster of the `slurm` tests (scripts/slurm-test-cluster.sh): installed
# when it can be; where it cannot (no package source reachable), setup-deps says so and goes on,
# and the Slurm test skips saying why. Nothing here starts a Slurm or munge service.
slurm_packages=(slurm-wlm munge)

missing_of() {
  local p
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      echo "$p"
    fi
  done
}
mapfile -t missing < <(missing_of "${packages[@]}")
mapfile -t missing_slurm < <(missing_of "${slurm_packages[@]}")
[ ${#missing[@]} -eq 0 ] && [ ${#missing_slurm[@]} -eq 0 ] && exit 0

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq || [ ${#missing[@]} -eq 0 ]
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup-deps: installing ${missing[*]}" >&2
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
if [ ${#missing_slurm[@]} -gt 0 ]; then
  echo "setup-deps: installing ${missing_slurm[*]} (the Slurm tests' cluster)" >&2
  if ! $sudo apt-get install -y -qq --no-install-recommends "${missing_slurm[@]}" >/dev/null; then
    echo "setup-deps: could not install ${missing_slurm[*]}: the Slurm tests will skip" >&2
  fi
fi
