#pragma once
// The contact between the two bodies while a run goes on (docs/physics.md, "The contact
// neck"): whether the bond at the contact is near failing, and how much elastic energy the
// collision has stored for a rebound. Sampled by simulate() with the restitution.
#include <cstdint>

#include "fourpop/material/material_parameters.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

struct ContactSample {
  double time_s = 0;
  // Particles with a particle of the other body within the kernel support 2h̄: the neck.
  std::uint64_t neck_particles = 0;
  // Over the neck: min p/|T(φ)| (−1: on the tensile yield curve, failing) and max σ₁/|T(φ)|,
  // σ₁ the largest principal stress of σ = −p I + S (> 0: tension; above 1, the neck pulls
  // harder than the dust's tensile strength). Both 0 without a neck.
  double min_pressure_over_tensile_strength = 0;
  double max_tension_over_tensile_strength = 0;
  double stored_elastic_energy_j = 0;  // in all particles (volumetric + shear), J
};

// The sample of the current state. `support_factor` is the kernel support over h (2 for both
// kernels). Builds its own cell list, O(N).
ContactSample sample_contact(const ParticleSet& particles, const MaterialParameters& material,
                             double support_factor, double time_s, int threads);

}  // namespace fourpop
