#!/usr/bin/env bash
# The seed paper's velocity study (docs/physics.md, "The velocity study"): head-on collisions of
# a 6 cm projectile onto a 10 cm target, φ = 0.35 both, at the 20 velocities of the paper's
# Table 4 (shared/docs/seed-results.tex), run locally with `fourpop run`. Resumable: each
# finished collision is one line of OUT/outcomes.jsonl (the protobuf JSON of fourpop.v1.Outcome
# without its contact-neck time series, which OUT/run_vV.json keeps), and a rerun skips every
# velocity already there. Studies may share OUT on one machine (two shells, each with its own
# --velocities or the same ones): each velocity is claimed with a lock (OUT/run_vV.lock) for the
# whole of its run, and checked against the JSONL when it is claimed, so none runs twice. OUT/table.md is rewritten from the JSONL after each collision, and
# OUT/figures (fourpop report: the populations, filling factors, energies and power laws against
# velocity, PNG and CSV) once the study ends.
#
# Usage: scripts/velocity-study.sh --spacing DX --out DIR [options]
#   --spacing DX        lattice spacing Δx, m (7.8 mm: 0.0078, 10,762 particles)
#   --out DIR           where outcomes.jsonl, table.md and the per-run logs go
#   --velocities "V…"   a subset of velocities, m/s (default: the paper's 20)
#   --numerics JSON     a Numerics object merged into every spec (default {}: the code's defaults)
#   --slow-cap S        end-time cap for v <= 1 m/s, s (default 1.7, the paper's B2 end time);
#   --fast-cap S        end-time cap for v > 1 m/s, s (default 0.8, the time of the paper's
#                       fragmentation snapshots; the automatic cap, 0.26 s at 17.5 m/s, ends
#                       some fragmenting runs before their fragments have stopped breaking up);
#                       every run ends earlier once its outcome has settled
#   --jobs N            collisions at once, one thread each (default 1)
#   --checkpoint-interval S
#                       each run checkpoints its whole state into OUT/run_vV.ckpt every S
#                       seconds of wall time (default 600; 0: none) and on SIGTERM (exit 7), and
#                       a rerun of the study resumes it from there (docs/deploy.md, "Checkpoints")
#   --table-only        only rewrite OUT/table.md from OUT/outcomes.jsonl
# Environment: FOURPOP (default build/bin/fourpop).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
fourpop=${FOURPOP:-$root/build/bin/fourpop}
paper_velocities="0.1 0.2 1.0 1.25 1.5 1.75 2.0 2.2 2.5 4.0 5.0 6.0 7.5 10.5 11.5 12.5 15.0 17.5 25.0 27.5"

usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
die() { echo "velocity-study: $*" >&2; exit 2; }

spacing="" out="" velocities=$paper_velocities numerics="{}" slow_cap=1.7 fast_cap=0.8 jobs=1
table_only=0 checkpoint_interval=600
while [ $# -gt 0 ]; do
  case "$1" in
    --spacing) spacing=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --velocities) velocities=${2:?}; shift 2 ;;
    --numerics) numerics=${2:?}; shift 2 ;;
    --slow-cap) slow_cap=${2:?}; shift 2 ;;
    --fast-cap) fast_cap=${2:?}; shift 2 ;;
    --jobs) jobs=${2:?}; shift 2 ;;
    --checkpoint-interval) checkpoint_interval=${2:?}; shift 2 ;;
    --table-only) table_only=1; shift ;;
    -h | --help) usage ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ -n "$out" ] || die "--out is required"
command -v jq >/dev/null || die "jq is needed (scripts/setup-deps.sh installs it)"
mkdir -p "$out"
jsonl=$out/outcomes.jsonl
touch "$jsonl"

# One row per collision, sorted by velocity: the four populations' masses, φ1, the restitution
# (its peak over the run and its end value), the energy channels (J) and the contact diagnostics
# (docs/physics.md, "The contact neck").
write_table() {
  {
    echo "| v (m/s) | class | type | settled | m1 (kg) | m2 (kg) | m_pw (kg) | m_sr (kg) | φ1 | restitution peak, end | viscous | shear | compaction | expansion | AS work | peak stored | neck min p/\|T\| | neck max σ₁/\|T\| | t (s) | wall (s) |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    jq -s -r 'sort_by(.spec.velocity_mps)[] |
      def g: if . == null then 0 else . end;
      def f3: (. | g) as $x | if $x == 0 then "0" else ($x * 1000 | round / 1000 | tostring) end;
      def e: (. | g) as $x | if ($x | fabs) < 1e-4 and $x != 0 then ($x * 1e7 | round / 1e7 | tostring)
             else ($x * 10000 | round / 10000 | tostring) end;
      .diagnostics as $d |
      [ (.spec.velocity_mps | tostring), .classification.broad,
        (.classification.guttler | sub("^GUTTLER_"; "") | sub("_TYPE_UNSPECIFIED"; "")),
        (if .settled then "yes" else "no" end),
        (.largest.mass_kg | f3), (.second.mass_kg | f3), (.power_law.mass_kg | f3),
        (.sub_resolution.mass_kg | f3), (.largest.filling_factor_mean | f3),
        ((if $d.peak_restitution != null then $d.peak_restitution
          else [$d.restitution_history[]?.restitution] | max end | f3) + ", " + ($d.restitution | f3)),
        ($d.viscous_dissipation_j | e),
        (($d.von_mises_dissipation_j | g) + ($d.stress_work_residual_j | g) | e),
        ($d.compaction_dissipation_j | e), ($d.expansion_dissipation_j | e),
        ($d.artificial_stress_work_j | e), ($d.peak_stored_elastic_energy_j | e),
        ($d.neck_min_pressure_over_tensile_strength | f3),
        ($d.neck_max_tension_over_tensile_strength | f3),
        ($d.simulated_time_s | f3), ($d.wall_time_s | g | round | tostring) ]
      | "| " + join(" | ") + " |"' "$jsonl"
  } >"$out/table.md.partial"
  mv "$out/table.md.partial" "$out/table.md"
}

# write_table under the lock the runs append with, an flock on the JSONL itself (no lock file is
# left in OUT): two studies sharing OUT each rewrite the table when they end, and one's
# table.md.partial must not be moved away under the other.
write_table_locked() { (flock 9; write_table) 9<"$jsonl"; }

if [ "$table_only" = 1 ]; then write_table_locked; exit 0; fi
[ -n "$spacing" ] || die "--spacing is required"
[ -x "$fourpop" ] || die "no fourpop binary at $fourpop (run scripts/build.sh, or set FOURPOP)"
jq -e 'type == "object"' <<<"$numerics" >/dev/null 2>&1 || die "--numerics must be a JSON object"
[[ "$checkpoint_interval" =~ ^[0-9]+$ ]] ||
  die "--checkpoint-interval must be a whole number of seconds (0: no checkpoints)"

# Whether velocity $1 has its outcome in the JSONL.
has_outcome() {
  [ "$(jq -s --argjson v "$1" 'any(.[]; .spec.velocity_mps == $v)' "$jsonl")" = true ]
}

# The collision at velocity $1, appended to the JSONL when it ends with an outcome. It runs only
# while this study holds the velocity's lock (another study on the same OUT may have it), and
# only if no study has stored its outcome since this one was started.
run_one() {
  local v=$1
  exec 8>"$out/run_v$v.lock"
  if ! flock -n 8; then
    echo "velocity-study: v = $v m/s is running in another study on $out, skipped" >&2
    return 0
  fi
  if has_outcome "$v"; then
    echo "velocity-study: v = $v m/s already in $jsonl, skipped" >&2
    return 0
  fi
  local spec log end_time status=0
  local checkpoint=()
  [ "$checkpoint_interval" = 0 ] ||
    checkpoint=(--checkpoint "$out/run_v$v.ckpt" --checkpoint-interval "$checkpoint_interval")
  end_time=$(jq -n --argjson v "$v" --argjson slow "$slow_cap" --argjson fast "$fast_cap" \
    'if $v <= 1 then $slow else $fast end')
  spec=$(jq -n --argjson v "$v" --argjson dx "$spacing" --argjson n "$numerics" \
    --argjson cap_s "$end_time" \
    '{target: {radius_m: 0.10, filling_factor: 0.35}, projectile: {radius_m: 0.06, filling_factor: 0.35},
      velocity_mps: $v, impact_parameter_m: 0, lattice_spacing_m: $dx,
      numerics: ({threads: 1} + $n)} + (if $cap_s == null then {} else {end_time_s: $cap_s} end)')
  log=$out/run_v$v.log
  echo "$spec" >"$out/spec_v$v.json"
  echo "velocity-study: v = $v m/s started ($(date -u +%H:%M:%S))" >&2
  "$fourpop" run --spec "$out/spec_v$v.json" --format json "${checkpoint[@]}" \
    >"$out/run_v$v.json" 2>>"$log" || status=$?
  if [ "$status" = 0 ]; then
    # One line each: appends of a few kB from parallel jobs are whole lines (O_APPEND, < PIPE_BUF
    # is not guaranteed for longer lines, so the lock serialises them). Fd 9 is only flocked,
    # never read, so the append to the same file is safe.
    # shellcheck disable=SC2094
    (flock 9; jq -c 'del(.diagnostics.contact_history)' \
      "$out/run_v$v.json" >>"$jsonl"; write_table) 9<"$jsonl"
    echo "velocity-study: v = $v m/s done: $(jq -r '.classification.broad' "$out/run_v$v.json")" >&2
  elif [ "$status" = 7 ]; then
    echo "velocity-study: v = $v m/s interrupted; rerun the study to resume it from $out/run_v$v.ckpt" >&2
  else
    echo "velocity-study: v = $v m/s FAILED (see $log)" >&2
  fi
}
export -f run_one write_table has_outcome
export fourpop spacing numerics slow_cap fast_cap out jsonl checkpoint_interval

todo=()
for v in $velocities; do
  if has_outcome "$v"; then
    echo "velocity-study: v = $v m/s already in $jsonl, skipped" >&2
  else
    todo+=("$v")
  fi
done
if [ ${#todo[@]} -gt 0 ]; then
  printf '%s\n' "${todo[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {}
fi
write_table_locked
# The paper's figures of its study, from the outcomes (docs/cli.md, "report").
if [ ! -s "$jsonl" ]; then
  figures=" (no figures: no outcomes yet)"
elif "$fourpop" report --from "$jsonl" --output-dir "$out/figures" >/dev/null; then
  figures=", figures in $out/figures"
else
  figures=" (no figures: fourpop report failed)"
fi
echo "velocity-study: $(wc -l <"$jsonl") outcomes in $jsonl; table in $out/table.md${figures:-}" >&2
