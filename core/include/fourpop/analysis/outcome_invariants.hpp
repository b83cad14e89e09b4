#pragma once
// Invariants every outcome satisfies before it leaves the core (collision.hpp). A violation is a
// bug in the analysis, reported as InvariantViolation naming the broken invariant.
#include "fourpop/analysis/outcome.hpp"

namespace fourpop {

// Relative tolerance of the mass invariant. Every mass in the analysis is a compensated
// (Neumaier) sum, whose error is about one rounding (1.1e-16) of the result whatever the number
// of particles; population totals and the check itself add a handful more roundings. 1e-12 is
// therefore ~10^4 times the expected round-off, yet small enough that losing a single particle
// of a 20-million-particle run (5e-8 of the mass) is caught.
inline constexpr double kMassInvariantTolerance = 1e-12;

// Relative tolerance of the energy identity final = Σ populations + removed: each term is itself a
// compensated sum, so the same argument as for the masses applies.
inline constexpr double kEnergyInvariantTolerance = 1e-12;

// Checks, given the initial total mass Σ m_i at t = 0 (kg):
// - Σ population masses + removed mass = initial mass (relative kMassInvariantTolerance);
// - the bodies' initial masses add up to the same initial mass;
// - m1 >= m2 >= every power-law fragment; every power-law fragment >= 2 particles;
// - particle counts add up to final_particles; fragment counts match the populations'
//   definitions and the per-fragment records; the second fragment has >= 2 particles or is zero;
// - filling factors min <= mean <= max, fractions in [0, 1], energies finite and >= 0;
// - energy: final = Σ population energies + removed, dissipated = initial − final (both frames);
// - mass transfer within the masses of the fragments it describes.
// Throws InvariantViolation with the first broken invariant.
void check_outcome_invariants(const Outcome& outcome, double initial_mass_kg);

}  // namespace fourpop
