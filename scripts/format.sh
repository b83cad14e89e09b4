#!/usr/bin/env bash
# Formats the C++ sources with the committed .clang-format (Debian 12's clang-format 14), or with
# --check reports every file that differs and exits 1 (what .ci/run runs).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if [ "${1:-}" = "--check" ]; then
  clang-format --dry-run --Werror "${files[@]}"
  echo "format: ${#files[@]} files follow .clang-format" >&2
else
  clang-format -i "${files[@]}"
fi
