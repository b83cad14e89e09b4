// SPH throughput on the paper geometry (docs/design.md §7): 6 cm projectile onto a 10 cm target,
// φ = 0.35, v0 = 1 m/s, Δx = 5.2 mm (≈36,000 particles), full physics (porosity EOS, Jaumann
// stress, von Mises, artificial viscosity and stress). One benchmark iteration = one accepted
// step (all rate evaluations of the step). Run: build/bin/fourpop-bench
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/kernel/smoothing_kernel.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/neighbour/cell_list.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "fourpop/simulation.hpp"

namespace fourpop {
namespace {

// Neighbours per particle within the support 2h̄ (without the skin): the count every ns per
// neighbour figure in docs/numerics.md is quoted with.
double full_neighbours_per_particle(const ParticleSet& p, const Numerics& numerics) {
  const double support = SmoothingKernel(numerics.kernel).support_factor();
  double max_h = 0;
  for (double h : p.smoothing_length) max_h = std::max(max_h, h);
  CellList cells;
  cells.build(p.x, p.y, p.z, support * max_h);
  NeighbourList full;
  cells.neighbours(p.x, p.y, p.z, p.smoothing_length, support, 1, full);
  return double(full.interactions()) / double(p.size());
}

// Peak resident memory of this process so far (VmHWM), bytes; 0 where /proc is unavailable.
double peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::stod(line.substr(6));
  return 0;
}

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

void paper_geometry_step(benchmark::State& state, bool kernel_gradient_correction) {
  CollisionSpec spec = paper_geometry(std::uint32_t(state.range(0)));
  spec.numerics.kernel_gradient_correction = kernel_gradient_correction;
  const MaterialParameters material = material_preset(spec.material.preset);
  CollisionBodies bodies = make_collision_bodies(spec, material);
  KickDriftKick stepper(bodies.particles, material, spec.numerics);
  // Into contact first, so the steps measured include compaction and shear at the interface.
  while (stepper.time() < 0.008) stepper.step(1.0);
  const PhaseTimes before = stepper.phase_times();
  const std::uint64_t steps_before = stepper.steps();
  const std::uint64_t builds_before = stepper.neighbour_list_builds();
  std::uint64_t particle_steps = 0;
  for (auto _ : state) {
    particle_steps += bodies.particles.size();
    stepper.step(1.0);
  }
  const PhaseTimes& after = stepper.phase_times();
  const double steps = double(stepper.steps() - steps_before);
  const double total = after.total_s() - before.total_s();
  const double full = full_neighbours_per_particle(bodies.particles, spec.numerics);
  state.counters["particles"] = double(bodies.particles.size());
  state.counters["ns_per_neighbour"] =
      1e9 * total / (full * double(after.particle_evaluations - before.particle_evaluations));
  state.counters["full_neighbours"] = full;
  state.counters["list_builds_per_step"] =
      double(stepper.neighbour_list_builds() - builds_before) / steps;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(double(particle_steps), benchmark::Counter::kIsRate);
  // Per entry of the list the pair pass ran on (the pruned list: its skin pairs included).
  state.counters["ns_per_list_entry"] =
      1e9 * total / double(after.interactions - before.interactions);
  state.counters["list_entries_per_particle"] =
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

void BM_PaperGeometryStep(benchmark::State& state) {
  paper_geometry_step(state, false);
}

// The same with the kernel-gradient correction (numerics.kernel_gradient_correction): its cost.
void BM_PaperGeometryStepCorrected(benchmark::State& state) {
  paper_geometry_step(state, true);
}

// The paper's resolution (Δx = 2.6 mm, ≈ 290,000 particles, 2 threads) from the set-up (the
// closest pairs already interact), a few steps: memory per particle and peak resident memory
// (docs/deploy.md sizing), and the step time at full size. Run alone with
// --benchmark_filter=PaperResolution (under /usr/bin/time -v for the process's max RSS).
void BM_PaperResolutionStep(benchmark::State& state) {
  CollisionSpec spec = paper_geometry(2);
  spec.lattice_spacing_m = 0.0026;
  const MaterialParameters material = material_preset(spec.material.preset);
  CollisionBodies bodies = make_collision_bodies(spec, material);
  const double before_stepper = peak_resident_bytes();
  KickDriftKick stepper(bodies.particles, material, spec.numerics);
  stepper.step(1.0);
  const PhaseTimes before = stepper.phase_times();
  const std::uint64_t steps_before = stepper.steps();
  for (auto _ : state) stepper.step(1.0);
  const double n = double(bodies.particles.size());
  const double steps = double(stepper.steps() - steps_before);
  state.counters["particles"] = n;
  state.counters["ms_per_step"] =
      1e3 * (stepper.phase_times().total_s() - before.total_s()) / steps;
  state.counters["peak_rss_MB"] = peak_resident_bytes() / 1e6;
  state.counters["bytes_per_particle"] = (peak_resident_bytes() - before_stepper) / n;
  state.counters["list_entries_per_particle"] = double(stepper.neighbour_list().interactions()) / n;
}

BENCHMARK(BM_PaperResolutionStep)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK(BM_PaperGeometrySimulate)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);

// UseRealTime: the rate counters are per wall second. (Google Benchmark's default divides by the
// main thread's CPU time, which overstates a multi-threaded run whenever the other thread waits.)
BENCHMARK(BM_PaperGeometryStep)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20)
    ->UseRealTime();
BENCHMARK(BM_PaperGeometryStepCorrected)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20)
    ->UseRealTime();

}  // namespace
}  // namespace fourpop

BENCHMARK_MAIN();
