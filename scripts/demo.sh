#!/usr/bin/env bash
# The main job (docs/design.md §6): builds fourpop, starts fourpopd on loopback with a throw-away
# SQLite catalogue, submits a small collision with `fourpop submit --wait`, prints its
# four-population record with `fourpop show`, and stops the daemon. Idempotent: every run uses a
# fresh temporary catalogue, removed on exit, and stops the daemon it started whatever happens.
# FOURPOP_DEMO_PORT picks the port (default: the first free one from 50051); BUILD_DIR is
# honoured as by build.sh; FOURPOP_DEMO_NO_BUILD=1 uses the binaries already in BUILD_DIR.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}

if [ "${FOURPOP_DEMO_NO_BUILD:-0}" != 1 ]; then
  "$root/scripts/setup-deps.sh"
  "$root/scripts/build.sh"
fi

bin=$build_dir/bin
work=$(mktemp -d "${TMPDIR:-/tmp}/fourpop-demo.XXXXXX")
daemon_pid=""
cleanup() {
  if [ -n "$daemon_pid" ] && kill -0 "$daemon_pid" 2>/dev/null; then
    kill -TERM "$daemon_pid" 2>/dev/null || true
    wait "$daemon_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

port_in_use() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
port=${FOURPOP_DEMO_PORT:-50051}
if [ -z "${FOURPOP_DEMO_PORT:-}" ]; then
  while port_in_use "$port"; do port=$((port + 1)); done
fi
server=127.0.0.1:$port
fourpop() { "$bin/fourpop" --server "$server" "$@"; }

echo "demo: starting fourpopd on $server (catalogue $work/fourpop.db)" >&2
"$bin/fourpopd" --listen "$server" --db "$work/fourpop.db" --workers 1 \
  --threads-per-job "$(nproc)" --log-level warn &
daemon_pid=$!

for _ in $(seq 1 100); do
  if fourpop health >/dev/null 2>&1; then break; fi
  if ! kill -0 "$daemon_pid" 2>/dev/null; then echo "demo: fourpopd did not start" >&2; exit 1; fi
  sleep 0.1
done
fourpop health >&2

# A 1.2 cm projectile onto a 2 cm target at 1 m/s, Δx = 4 mm, end time left to the code: the run
# goes on until the four populations have settled (docs/model.md §8, docs/numerics.md "Settling"),
# a few thousand steps of a few hundred particles, well under a minute on two cores.
cat >"$work/collision.json" <<'EOF'
{"target": {"radius_m": 0.02, "filling_factor": 0.35},
 "projectile": {"radius_m": 0.012, "filling_factor": 0.35},
 "velocity_mps": 1.0, "impact_parameter_m": 0.0,
 "lattice_spacing_m": 0.004}
EOF

echo "demo: fourpop submit --wait --spec collision.json" >&2
fourpop --format json submit --wait --spec "$work/collision.json" >"$work/outcome.json"
job=$(sed -n 's/.*"job_id": *"\([^"]*\)".*/\1/p' "$work/outcome.json" | head -n 1)
if [ -z "$job" ]; then echo "demo: no job id in the outcome" >&2; exit 1; fi

echo "demo: fourpop show $job" >&2
fourpop show "$job"

kill -TERM "$daemon_pid"
wait "$daemon_pid"
daemon_pid=""
echo "demo: fourpopd stopped" >&2
