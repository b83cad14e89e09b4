#pragma once
// Totals of a particle set for conservation diagnostics (docs/model.md §9). Sums run in long double
// in index order so that the diagnostic's own round-off stays below what it measures.
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

double total_mass(const ParticleSet& particles);
Vec3 centre_of_mass(const ParticleSet& particles);
Vec3 linear_momentum(const ParticleSet& particles);
// Σ m (r − about) × v.
Vec3 angular_momentum(const ParticleSet& particles, const Vec3& about);
// Σ ½ m v².
double kinetic_energy(const ParticleSet& particles);

}  // namespace fourpop
