#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite with ctest. This is CI's command.
# Tests labelled "validation" are long runs and are skipped here; run them with
#   ctest --test-dir build -L validation --output-on-failure
# The `slurm` label (tests/slurm/) runs here: it starts a single-node Slurm of its own
# (scripts/slurm-test-cluster.sh, as root; setup-deps installs slurm-wlm and munge) for about
# 40 s, and skips saying why where Slurm is not installed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup-deps.sh"
"$root/scripts/build.sh"
jobs=${JOBS:-$(nproc)}
ctest --test-dir "${BUILD_DIR:-$root/build}" --output-on-failure --parallel "$jobs" -LE validation
