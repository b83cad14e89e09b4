#pragma once
// From the final particle state to the four-population outcome (docs/model.md §6–§8): label
// fragments (friends_of_friends), sort them into populations (four_populations), fit the power-law
// population (power_law_fit), account for energy (energy_budget) and mass transfer
// (mass_transfer), classify (guttler_classes), and check the invariants (outcome_invariants).
//
// Frame: every velocity and energy of a population or fragment is measured in the centre-of-mass
// frame of the whole system, whose velocity is Σ m v / Σ m of the initial state (t = 0). Momentum
// is conserved to round-off by the SPH scheme, so this is also the frame of the final particles
// plus the removed ones (to the run's linear-momentum error, a diagnostic).
#include <map>
#include <string>

#include "fourpop/analysis/guttler_classes.hpp"
#include "fourpop/analysis/outcome.hpp"
#include "fourpop/analysis/power_law_fit.hpp"
#include "fourpop/run_result.hpp"

namespace fourpop {

struct AnalysisOptions {
  double linking_length_m = 0;  // friends-of-friends linking length, m (> 0)
  PowerLawFitOptions power_law_fit;
  ClassificationTolerances tolerances;
  double filling_factor_bin_width = 0.01;  // power-law φ histogram (docs/model.md §6)
};

// docs/model.md §6 default: linking_length_factor · h with h the largest smoothing length (h is
// half the kernel support, so the default factor 2 links exactly the particles that still
// interact). Throws SpecError("numerics.linking_length_factor") when the product is not positive.
double linking_length(const ParticleSet& particles, const Numerics& numerics);

// The analysis choices, for the outcome's provenance.
std::map<std::string, std::string> analysis_choices(const AnalysisOptions& options);

// Fills every field the final state determines: populations, power_law_fit,
// power_law_filling_factor, classification, energy, removed_mass_kg, mass_transfer, initial,
// diagnostics, final_particles, fragments. Leaves spec and provenance to the caller. Checks the
// invariants before returning (throws InvariantViolation).
Outcome analyse_collision(const SimulationResult& result, const AnalysisOptions& options);

}  // namespace fourpop
