// SPH throughput on the paper geometry (DESIGN.md §5): 6 cm projectile onto a 10 cm target,
// φ = 0.35, v0 = 1 m/s, Δx = 5.2 mm (≈36,000 particles), full physics (porosity EOS, Jaumann
// stress, von Mises, artificial viscosity and stress). One benchmark iteration = one accepted
// step (all rate evaluations of the step). Run: build/bin/fourpop-bench
#include <benchmark/benchmark.h>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "fourpop/sph/simulation.hpp"

namespace fourpop {
namespace {

CollisionSpec paper_geometry(std::uint32_t threads) {
  CollisionSpec s;
  s.target = {0.10, 0.35, {0, 0, 0}};
  s.projectile = {0.06, 0.35, {0, 0, 0}};
  s.velocity_mps = 1.0;
  s.lattice_spacing_m = 0.0052;
  s.end_time_s = 1.0;
  s.numerics.threads = threads;
  return s;
}

void BM_PaperGeometryStep(benchmark::State& state) {
  const CollisionSpec spec = paper_geometry(std::uint32_t(state.range(0)));
  const MaterialParameters material = material_preset(spec.material.preset);
  CollisionBodies bodies = make_collision_bodies(spec, material);
  KickDriftKick stepper(bodies.particles, material, spec.numerics);
  // Into contact first, so the steps measured include compaction and shear at the interface.
  while (stepper.time() < 0.008) stepper.step(1.0);
  const PhaseTimes before = stepper.phase_times();
  const std::uint64_t steps_before = stepper.steps();
  std::uint64_t particle_steps = 0;
  for (auto _ : state) {
    particle_steps += bodies.particles.size();
    stepper.step(1.0);
  }
  const PhaseTimes& after = stepper.phase_times();
  const double steps = double(stepper.steps() - steps_before);
  const double total = after.total_s() - before.total_s();
  state.counters["particles"] = double(bodies.particles.size());
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(double(particle_steps), benchmark::Counter::kIsRate);
  state.counters["ns_per_interaction"] =
      1e9 * total / double(after.interactions - before.interactions);
  state.counters["neighbours_per_particle"] =
      double(after.interactions - before.interactions) /
      double(after.particle_evaluations - before.particle_evaluations);
  state.counters["evaluations_per_step"] = double(after.evaluations - before.evaluations) / steps;
  state.counters["ms_neighbours"] = 1e3 * (after.neighbours_s - before.neighbours_s) / steps;
  state.counters["ms_forces"] = 1e3 * (after.forces_s - before.forces_s) / steps;
  state.counters["ms_eos_stress"] = 1e3 * (after.material_s - before.material_s) / steps;
  state.counters["ms_integration"] = 1e3 * (after.integration_s - before.integration_s) / steps;
  state.counters["dt_us"] = 1e6 * stepper.proposed_time_step();
}

// The whole simulate() path (validation, set-up, stepping, removal, diagnostics) on the same
// geometry to 12 ms (contact at ~5 ms), reporting its own diagnostics.
void BM_PaperGeometrySimulate(benchmark::State& state) {
  CollisionSpec spec = paper_geometry(std::uint32_t(state.range(0)));
  spec.end_time_s = 0.012;
  SimulationResult result;
  for (auto _ : state) result = simulate(spec, {}, {});
  const SimulationDiagnostics& d = result.diagnostics;
  state.counters["particles"] = double(result.particles.size());
  state.counters["steps"] = double(d.steps);
  state.counters["rejected_steps"] = double(d.rejected_steps);
  state.counters["particle_steps_per_s"] = d.particle_steps_per_s;
  state.counters["linear_momentum_error"] = d.linear_momentum_error;
  state.counters["angular_momentum_error"] = d.angular_momentum_error;
  state.counters["min_dt_us"] = 1e6 * d.min_time_step_s;
  state.counters["s_neighbours"] = d.neighbour_time_s;
  state.counters["s_forces"] = d.force_time_s;
  state.counters["s_eos_stress"] = d.material_time_s;
  state.counters["s_integration"] = d.integration_time_s;
}

BENCHMARK(BM_PaperGeometrySimulate)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK(BM_PaperGeometryStep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace
}  // namespace fourpop

BENCHMARK_MAIN();
