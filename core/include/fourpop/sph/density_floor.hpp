#pragma once
// The density floor (docs/model.md §4, "The density floor"): no particle's density falls below
// its own kernel contribution,
//   ρ_i ≥ ρ_min,i = m_i W(0, h_i)        (cubic spline: m_i / (π h_i³) ≈ 0.18 ρ0 at h = 1.2 Δx),
// the density the summation form ρ_i = Σ_j m_j W_ij gives a particle with no neighbour, and so the
// least an SPH particle can represent. The integrated continuity equation dρ_i/dt = −ρ_i ∇·v has no
// such bound: in a dispersing cloud of failed dust a particle's ρ can fall by orders of magnitude,
// its volume m/ρ then dominates its neighbours' ∇v sums, and their density change drives the time
// step to zero (docs/physics.md, the 5.2 mm study). The floor bounds every volume by 1/W(0, h).
#include <cstdint>
#include <span>

#include "fourpop/kernel/smoothing_kernel.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// W(0, h) h³ for the run's kernel: ρ_min = m · unit_self_weight / h³.
inline double kernel_unit_self_weight(KernelType type) {
  return SmoothingKernel(type).value(0.0, 1.0);
}

inline double density_floor(double mass, double h, double unit_self_weight) noexcept {
  return mass * unit_self_weight / (h * h * h);
}

// Raises every density below its floor to the floor, except for `prescribed` particles (whose ρ
// a test sets). Called inside a parallel region it shares the particles among the team (a
// static schedule without a barrier, so each thread floors the densities it has just written in
// an earlier static loop over the same particles); outside one it runs on the calling thread.
void apply_density_floor(ParticleSet& particles, double unit_self_weight,
                         std::span<const std::uint8_t> prescribed);

}  // namespace fourpop
