#pragma once
// The contact between the two bodies while a run goes on (docs/physics.md, "The contact
// neck"): whether the bond at the contact is near failing, and how much elastic energy the
// collision has stored for a rebound. Sampled with the restitution by the run loop's
// RestitutionSampler (core/src/run/restitution_sampler.cpp); ContactSample is a run record
// (fourpop/run_result.hpp).
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/neighbour/neighbour_list.hpp"
#include "fourpop/run_result.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// The sample of the current state. `support_factor` is the kernel support over h (2 for both
// kernels). `list`: a neighbour list holding every pair within the support at the current
// positions, and maybe more (distances are tested), as the integrator's Verlet list does after
// a step (KickDriftKick::current_neighbour_list); without one it builds its own on a cell list.
// The sample is the same either way. O(N) on `threads` threads.
ContactSample sample_contact(const ParticleSet& particles, const MaterialParameters& material,
                             double support_factor, double time_s, int threads,
                             const NeighbourList* list = nullptr);

}  // namespace fourpop
