#pragma once
// Monaghan (2000) artificial stress against the tensile instability (Gray, Monaghan & Swift 2001,
// eqs. 4.6–4.9), docs/model.md §4. Per particle R = Q diag(R_a) Qᵀ in the principal frame of σ with
// R_a = −ε σ_a / ρ² for tensile σ_a > 0 and 0 otherwise; the pair term is f_ij^n (R_i + R_j) with
// f_ij = W(r_ij) / W(Δp_ij), Δp_ij the pair-mean current spacing (m/ρ)^(1/3) (docs/model.md §4).

#include "fourpop/sph/tensor.hpp"

namespace fourpop {

// The reference q_ref = Δp_ij/h̄ of the pair weight f_ij = w(q)/w(q_ref), capped at 1. Dust
// expanded below φ ≈ 0.2 (at h = 1.2 Δx, from φ 0.35) has a mean spacing beyond h, and as it
// nears the support 2h, w(q_ref) → 0 and f_ij⁴ diverges: a failed particle spread to φ = 0.04
// next to dust in tension got f⁴ ≈ 10⁷ and 23 km/s. Denser dust is unaffected.
constexpr double artificial_stress_reference_q(double mean_spacing_over_h) noexcept {
  return mean_spacing_over_h < 1.0 ? mean_spacing_over_h : 1.0;
}

// R for a particle with stress σ (Pa) and density ρ; ε is numerics.tensile_epsilon.
SymmetricTensor3 artificial_stress(const SymmetricTensor3& stress, double density, double epsilon);

}  // namespace fourpop
