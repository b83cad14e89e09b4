#include "fourpop/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "fourpop/analysis/collision_analysis.hpp"
#include "fourpop/analysis/settling.hpp"
#include "fourpop/error.hpp"
#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/io/checkpoint.hpp"
#include "fourpop/io/state_stream.hpp"
#include "fourpop/kernel/smoothing_kernel.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "fourpop/sph/conserved_quantities.hpp"
#include "run/checkpoint_schedule.hpp"
#include "run/energy_budget_closure.hpp"
#include "run/momentum_closure.hpp"
#include "run/progress_reporter.hpp"
#include "run/restitution_sampler.hpp"
#include "run/settling_watch.hpp"
#include "run/snapshot_schedule.hpp"
#include "run/step_statistics.hpp"

namespace fourpop {
namespace {

using Clock = std::chrono::steady_clock;

// The resolved material, the bodies (docs/model.md §5) as the initial and the current state, and
// what the analysis needs to know of them.
SimulationResult set_up(const CollisionSpec& spec) {
  SimulationResult result;
  result.material = material_preset(spec.material.preset);
  apply_material_overrides(result.material, spec.material.overrides);
  CollisionBodies bodies = make_collision_bodies(spec, result.material);
  result.bodies.target_particles = bodies.target_particles;
  result.bodies.projectile_particles = bodies.projectile_particles;
  for (std::size_t i = 0; i < bodies.particles.size(); ++i)
    (bodies.particles.body[i] == std::uint8_t(BodyId::target) ? result.bodies.target_mass_kg
                                                              : result.bodies.projectile_mass_kg) +=
        bodies.particles.mass[i];
  result.initial = bodies.particles;
  result.particles = std::move(bodies.particles);
  return result;
}

void append(ParticleSet& to, const ParticleSet& from) {
  for (std::size_t i = 0; i < from.size(); ++i) to.push_back_from(from, i);
}

// The initial state's checksum: a resumed run's set-up must have made the same bodies.
std::uint64_t initial_checksum(const ParticleSet& initial) {
  StateWriter w;
  write_particles(w, initial);
  return checkpoint_checksum(w.bytes());
}

// A checkpoint that passed its checks but whose state does not fit this run: it starts over.
struct RestoreRefused {
  std::string why;
};

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// The run loop (docs/design.md §3): set up, then step and hand the state to each owner at its
// cadence (core/src/run/): snapshots, restitution and contact samples, settling checks, progress,
// checkpoints; at the end the owners fill the diagnostics. With `resume`, the state after set-up
// is replaced by the checkpoint's before the loop starts (throws RestoreRefused when it does not
// fit).
SimulationResult run(const CollisionSpec& spec, const ProgressCallback& progress,
                     std::stop_token stop, CheckpointSchedule& checkpoints, Checkpoint* resume) {
  const auto wall_start = Clock::now();
  SimulationResult result = set_up(spec);
  const MaterialParameters material = result.material;
  const Vec3 centre = centre_of_mass(result.initial);
  const double end = end_time_cap_s(spec, material);
  SettlingResult& settling = result.settling;
  settling.end_time_cap_s = end;
  settling.automatic_cap = !spec.end_time_s.has_value();
  settling.criteria = settling_criteria(
      spec, material, std::min(result.bodies.target_particles, result.bodies.projectile_particles),
      linking_length(result.initial, spec.numerics));

  KickDriftKick stepper(result.particles, material, spec.numerics);
  const MomentumClosure momentum(result.initial, centre);
  const EnergyBudgetClosure energy(result.initial, material);
  RestitutionSampler restitution(
      result.initial, material, spec.velocity_mps, end, sound_crossing_time_s(spec, material),
      SmoothingKernel(spec.numerics.kernel).support_factor(), stepper.threads());
  SettlingWatch settling_watch(settling.criteria);
  SnapshotSchedule snapshots(spec.snapshots, end);
  StepStatistics statistics;
  const std::uint64_t initial_sum = checkpoints.enabled() ? initial_checksum(result.initial) : 0;
  double wall_before = 0, loop_wall_before = 0;  // of the calls before the checkpoint's
  if (resume) {
    // The sections in the order the loop below writes them.
    try {
      StateReader r(resume->payload());
      r.expect_tag("RUN0");
      if (r.u64() != initial_sum)
        throw CheckpointError("its initial state is not the one this run's set-up makes");
      wall_before = r.f64();
      loop_wall_before = r.f64();
      r.expect_tag("GONE");
      read_particles(r, result.removed);
      stepper.restore_state(r);
      statistics.restore_state(r);
      snapshots.restore_state(r);
      restitution.restore_state(r, result.diagnostics);
      settling_watch.restore_state(r);
      r.expect_end();
    } catch (const CheckpointError& e) {
      throw RestoreRefused{e.what()};
    }
    checkpoints.resumed(resume->info);
    std::string().swap(resume->file);
  }
  snapshots.write_due(stepper.time(), result.particles, material, false);
  const auto loop_start = Clock::now();
  ProgressReporter reporter(progress, end, loop_start, stepper.time());
  reporter.report(loop_start, stepper.time(), stepper.steps(), result.particles.size(),
                  settling_watch.text());
  checkpoints.start(loop_start);
  // Between two steps: the whole state into the checkpoint; throws Checkpointed when the run
  // stops there (Cancelled when it was asked to and the file could not be written).
  const auto write_checkpoint = [&](Clock::time_point now) {
    const bool stopping = checkpoints.stopping(stepper.steps());
    StateWriter w;
    w.tag("RUN0");
    w.u64(initial_sum);
    w.f64(wall_before + seconds(now - wall_start));
    w.f64(loop_wall_before + seconds(now - loop_start));
    w.tag("GONE");
    write_particles(w, result.removed);
    stepper.save_state(w);
    statistics.save_state(w);
    snapshots.save_state(w);
    restitution.save_state(w, result.diagnostics);
    settling_watch.save_state(w);
    const bool written =
        checkpoints.write(result.particles.size(), stepper.steps(), stepper.time(), w.bytes(), now);
    if (stopping && written)
      throw Checkpointed(checkpoints.path(), stepper.steps(), stepper.time(),
                         "stopped at step " + std::to_string(stepper.steps()) +
                             " with a checkpoint in " + checkpoints.path());
    if (stopping) throw Cancelled();
  };

  while (stepper.time() < end * (1 - 1e-12)) {
    if (stop.stop_requested()) {
      // A stop that comes with a checkpoint request (a daemon shutting down) saves first.
      if (checkpoints.enabled() && checkpoints.stopping(stepper.steps()))
        write_checkpoint(Clock::now());
      throw Cancelled();
    }
    double max_dt = snapshots.step_limit(stepper.time(), end - stepper.time());
    if (!(max_dt > 0)) max_dt = end - stepper.time();
    statistics.before_step(result.particles.size(), stepper.neighbour_list().interactions());
    stepper.step(max_dt);
    ParticleSet gone = stepper.remove_beyond(centre, spec.numerics.removal_radius_m);
    if (gone.size()) append(result.removed, gone);
    snapshots.write_due(stepper.time(), result.particles, material, false);
    restitution.observe(stepper.time(), result.particles, result.removed, result.diagnostics,
                        stepper.current_neighbour_list());
    if (settling_watch.observe(result.particles, stepper.time())) break;
    reporter.report_if_due(Clock::now(), stepper.time(), stepper.steps(), result.particles.size(),
                           settling_watch.text());
    if (checkpoints.due(Clock::now(), stepper.steps())) write_checkpoint(Clock::now());
  }
  settling_watch.finish(result.particles, stepper.time(), settling);
  snapshots.write_due(stepper.time(), result.particles, material, true);
  const double loop_wall = loop_wall_before + seconds(Clock::now() - loop_start);
  reporter.report(Clock::now(), stepper.time(), stepper.steps(), result.particles.size(),
                  settling_watch.text());

  SimulationDiagnostics& d = result.diagnostics;
  statistics.record(stepper, loop_wall, d);
  d.wall_time_s = wall_before + seconds(Clock::now() - wall_start);
  d.removed_particles = result.removed.size();
  momentum.record(result.particles, result.removed, spec.velocity_mps,
                  spec.target.radius_m + spec.projectile.radius_m, d);
  energy.close(stepper.energy_channels(), result.particles, result.removed, d);
  restitution.finish(result.particles, result.removed, d);  // after energy: the peak needs d's
  settling_watch.record(d);
  return result;
}

}  // namespace

// Resumes from the checkpoint when it is valid and fits, else starts from step 0 (the events say
// which and why).
SimulationResult simulate(const CollisionSpec& spec, const ProgressCallback& progress,
                          std::stop_token stop, const CheckpointOptions& options) {
  validate_spec(spec);
  CheckpointSchedule checkpoints(options, spec);
  if (std::optional<Checkpoint> saved = checkpoints.load()) {
    try {
      return run(spec, progress, stop, checkpoints, &*saved);
    } catch (const RestoreRefused& refused) {
      checkpoints.refused(refused.why);
    }
  }
  return run(spec, progress, stop, checkpoints, nullptr);
}

}  // namespace fourpop
