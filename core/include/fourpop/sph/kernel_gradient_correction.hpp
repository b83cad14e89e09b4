#pragma once
// The kernel-gradient correction of the velocity gradient (docs/model.md §4,
// numerics.kernel_gradient_correction; Randles & Libersky 1996, Bonet & Lok 1999): ∇v_i is
// multiplied by L_i = B_i⁻¹, the inverse of the moment B_i of the kernel gradients
// (kernel_moment_term in fourpop/sph/pair_terms.hpp), so that it is exact for a linear velocity
// field wherever B_i can be inverted, at a free surface and at the contact between the bodies
// too. It corrects ∇v and with it continuity (its trace), the stress rate and the Balsara
// factor, and the stress part of the momentum equation, each side of a pair with its own L
// (corrected_momentum_stress_term in fourpop/sph/pair_terms.hpp), so that the kinetic power of
// the stress forces is the stress work of the corrected ∇v.
#include <cstdint>
#include <span>
#include <vector>

#include "fourpop/neighbour/neighbour_list.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"
#include "fourpop/sph/tensor.hpp"

namespace fourpop {

// Below this det B_i the moment is not inverted and L_i = I. At h = 1.2 Δx a lattice particle
// has det B = 0.95 inside a body, 0.30 on a face, 0.088 on an edge and 0.025 at a corner, so
// every particle of a body's surface is corrected; a particle with neighbours on little more
// than a plane or a line (det B → 0, an L that would amplify noise without bound) is not.
inline constexpr double kMinMomentDeterminant = 1e-2;

// L = B⁻¹ (the adjugate over the determinant), or I where det B < kMinMomentDeterminant.
SymmetricTensor3 kernel_gradient_correction(const SymmetricTensor3& moment) noexcept;

// The corrected gradient g · L, (g L)[a][b] = Σ_c g[a][c] L[c][b], for g[a][b] = ∂v_a/∂x_b.
Tensor3 corrected_velocity_gradient(const Tensor3& g, const SymmetricTensor3& correction) noexcept;

// L_i of every particle on a FULL list (row i holds every neighbour j; pairs beyond
// support_factor · h̄_ij add nothing), from positions, h and volumes m/ρ, on `threads` threads;
// each row writes only its own L_i, so the result does not depend on the thread count.
void kernel_gradient_corrections(const ParticleSet& particles, const NeighbourList& list,
                                 KernelType kernel, double support_factor, int threads,
                                 std::vector<SymmetricTensor3>& corrections);

}  // namespace fourpop
