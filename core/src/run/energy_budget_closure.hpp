#pragma once
// The run's energy budget (docs/physics.md, the channels): the works and dissipations the
// stepper booked, the stored elastic energy at the start and the end, and the two residuals that
// close the budget by definition (SimulationDiagnostics in fourpop/run_result.hpp):
//   kinetic₀ = kinetic_end + viscous + stored_end − stored₀ + compaction + expansion
//              + von_mises + elastic_residual + stress_work_residual − artificial_stress_work
//              + budget_error
#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/run_result.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

class EnergyBudgetClosure {
 public:
  // The kinetic and stored elastic energy at t = 0.
  EnergyBudgetClosure(const ParticleSet& initial, const MaterialParameters& material);

  // The energy fields of d from the stepper's channels and the end state (kept and removed
  // particles together): the dissipations, the works, stored_elastic_energy_j,
  // stress_work_residual_j and energy_budget_error_j.
  void close(const EnergyChannels& channels, const ParticleSet& kept, const ParticleSet& removed,
             SimulationDiagnostics& d) const;

 private:
  const MaterialParameters& material_;
  double stored0_;
  double kinetic0_;
};

}  // namespace fourpop
