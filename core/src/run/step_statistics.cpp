#include "step_statistics.hpp"

#include "fourpop/integrate/time_step_limits.hpp"

namespace fourpop {

void StepStatistics::record(const KickDriftKick& stepper, double loop_wall_s,
                            SimulationDiagnostics& d) const {
  d.steps = stepper.steps();
  d.rejected_steps = stepper.rejected_steps();
  d.simulated_time_s = stepper.time();
  d.min_time_step_s = stepper.min_step_taken();
  d.particle_steps_per_s = loop_wall_s > 0 ? double(particle_steps_) / loop_wall_s : 0;
  d.threads = std::uint32_t(stepper.threads());
  const PhaseTimes& t = stepper.phase_times();
  d.neighbour_time_s = t.neighbours_s;
  d.force_time_s = t.forces_s;
  d.material_time_s = t.material_s;
  d.integration_time_s = t.integration_s;
  d.mean_neighbours = d.steps ? neighbour_sum_ / double(d.steps) : 0;
  d.mean_time_step_s = d.steps ? d.simulated_time_s / double(d.steps) : 0;
  d.mean_courant_time_step_s = d.steps ? stepper.courant_limit_sum() / double(d.steps) : 0;
  for (std::size_t k = 0; k < kTimeStepLimiters; ++k)
    if (const std::uint64_t count = stepper.steps_by_limiter()[k])
      d.steps_by_limiter[limiter_name(TimeStepLimiter(k))] = count;
}

}  // namespace fourpop
