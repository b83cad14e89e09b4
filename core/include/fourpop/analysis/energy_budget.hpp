#pragma once
// Energy accounting (docs/model.md §7). Initial: kinetic energy of both bodies at t = 0
// (translation and spin, both carried by the particle velocities). Final: Σ over the four
// populations of translational + rotational + vibrational energy, plus the removed particles'
// kinetic energy. Dissipated = initial − final. Reported in the centre-of-mass frame (the one that
// matters for dissipation) and in the lab frame.
#include "fourpop/analysis/four_populations.hpp"
#include "fourpop/analysis/outcome.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// Σ ½ m |v − frame|² over a particle set.
double kinetic_energy(const ParticleSet& particles, const Vec3& frame_velocity_mps);

// Σ m v / Σ m: the velocity of the centre of mass of `particles`.
Vec3 centre_of_mass_velocity(const ParticleSet& particles);

// `populations` must have been computed in the frame moving with `centre_of_mass_velocity_mps`.
// The lab-frame final energy is Σ ½ m v² over the final and removed particles, which by König's
// theorem is the population sum shifted to the lab, E_cm + V·P_cm + ½ M V².
EnergyBudget energy_budget(const ParticleSet& initial, const ParticleSet& final_particles,
                           const ParticleSet& removed, const PopulationAnalysis& populations,
                           const Vec3& centre_of_mass_velocity_mps);

}  // namespace fourpop
