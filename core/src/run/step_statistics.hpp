#pragma once
// What the steps of a run cost and what held them back: the particle steps and the neighbour-list
// size tallied before each step, and, at the end, the stepper's own counts (steps, rejections,
// phase times, limiters; docs/numerics.md, time integration) copied into the diagnostics.
#include <cstdint>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/io/state_stream.hpp"
#include "fourpop/run_result.hpp"

namespace fourpop {

class StepStatistics {
 public:
  // Before every step: the particles it moves and the list entries per particle it starts from.
  void before_step(std::size_t particles, std::uint64_t interactions) {
    particle_steps_ += particles;
    neighbour_sum_ += particles == 0 ? 0.0 : double(interactions) / double(particles);
  }

  // The step part of d; `loop_wall_s` is the wall time of the step loop.
  void record(const KickDriftKick& stepper, double loop_wall_s, SimulationDiagnostics& d) const;

  // For a checkpoint: the two tallies.
  void save_state(StateWriter& w) const {
    w.tag("STAT");
    w.u64(particle_steps_);
    w.f64(neighbour_sum_);
  }
  void restore_state(StateReader& r) {
    r.expect_tag("STAT");
    particle_steps_ = r.u64();
    neighbour_sum_ = r.f64();
  }

 private:
  std::uint64_t particle_steps_ = 0;
  double neighbour_sum_ = 0;
};

}  // namespace fourpop
