#!/usr/bin/env bash
# Configures and builds fourpop into build/ (Release by default). Binaries land in build/bin/.
# Usage: scripts/build.sh [extra cmake -D options]; BUILD_TYPE=Debug and BUILD_DIR=... are honoured.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}
build_type=${BUILD_TYPE:-Release}
jobs=${JOBS:-$(nproc)}

cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" "$@" >/dev/null
cmake --build "$build_dir" --parallel "$jobs"
