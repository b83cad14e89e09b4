#!/usr/bin/env bash
# Coverage-guided fuzzing with libFuzzer (clang-14, Debian 12) of the spec JSON parser + validator
# and the query filter parser (issue 14). The properties are those of tests/fuzz/fuzz_properties.hpp,
# which the GoogleTest property run (unit_client_fuzz_properties_test) also checks in every test run.
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60; e.g. 3600 for a long run)
# Needs: a normal build in $BUILD_DIR (default build/, libraries only) and clang-14 with libFuzzer:
#   FOURPOP_FUZZ_DEPS=1 scripts/setup-deps.sh
# The harness and the parsers it targets are compiled with clang and instrumented; the rest links
# from the g++ build. New inputs found go to $FUZZ_DIR/corpus-<target> (default build/fuzz), a
# crash to $FUZZ_DIR/crash-*; copy interesting ones into tests/fuzz/corpus/<target>/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}
fuzz_dir=${FUZZ_DIR:-$build_dir/fuzz}
seconds=${1:-60}
cxx=${FUZZ_CXX:-clang++-14}

command -v "$cxx" >/dev/null || { echo "fuzz.sh: $cxx not found (FOURPOP_FUZZ_DEPS=1 scripts/setup-deps.sh)" >&2; exit 2; }
cmake --build "$build_dir" --target fourpop_client fourpop_server >/dev/null
mkdir -p "$fuzz_dir"

flags=(-std=c++20 -O1 -g "-fsanitize=fuzzer,address" -DNDEBUG
       -DFMT_SHARED -DSPDLOG_COMPILED_LIB -DSPDLOG_FMT_EXTERNAL -DSPDLOG_SHARED_LIB
       -I"$build_dir/proto" -I"$root/client/src" -I"$root/core/include" -I"$root/proto/include" -I"$root/server/src"
       -I"$root/tests" -isystem /usr/include/eigen3)
# Instrumented copies of what the targets exercise; their archive members are then not linked.
instrumented=("$root/proto/src/strict_json.cpp" "$root/proto/src/convert.cpp"
              "$root/client/src/query_flags.cpp" "$root/client/src/numbers.cpp"
              "$root/core/src/scenario/collision_spec.cpp")
read -r -a system_libs <<<"$(pkg-config --libs grpc++ protobuf sqlite3 spdlog libpng)"
libs=("$build_dir/lib/libfourpop_client.a" "$build_dir/lib/libfourpop_server.a"
      "$build_dir/lib/libfourpop_api.a" "$build_dir/lib/libfourpop_core.a"
      "$build_dir/lib/libfourpop_proto.a"
      "$build_dir/lib/libfourpop_reflection_proto.a" "${system_libs[@]}"
      -L/usr/lib/x86_64-linux-gnu/hdf5/serial "-Wl,-rpath,/usr/lib/x86_64-linux-gnu/hdf5/serial"
      -lhdf5 -lgomp -lpthread)

for target in spec_json filter; do
  binary="$fuzz_dir/${target}_fuzzer"
  if [ ! -x "$binary" ] || [ -n "$(find "$root/tests/fuzz" "$root/proto/src" "$root/server/src" "$root/client/src" \
        "$root/core/src/scenario" "$build_dir/lib" -newer "$binary" -print -quit)" ]; then
    echo "fuzz.sh: building $binary" >&2
    nice -n 15 "$cxx" "${flags[@]}" "$root/tests/fuzz/${target}_fuzzer.cpp" "${instrumented[@]}" \
      "${libs[@]}" -o "$binary"
  fi
  corpus="$fuzz_dir/corpus-$target"
  mkdir -p "$corpus"
  echo "fuzz.sh: $target for $seconds s" >&2
  (cd "$fuzz_dir" && "$binary" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
     -dict="$root/tests/fuzz/$target.dict" -print_final_stats=1 \
     "$corpus" "$root/tests/fuzz/corpus/$target")
  rm -f "$fuzz_dir"/filter-fuzz-*.db*
done
