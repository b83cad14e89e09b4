#pragma once
// Monaghan (2000) artificial stress against the tensile instability (Gray, Monaghan & Swift 2001,
// eqs. 4.6–4.9), docs/model.md §4. Per particle R = Q diag(R_a) Qᵀ in the principal frame of σ with
// R_a = −ε σ_a / ρ² for tensile σ_a > 0 and 0 otherwise; the pair term is f_ij^n (R_i + R_j) with
// f_ij = W(r_ij) / W(Δp_ij), Δp_ij the pair-mean current spacing (m/ρ)^(1/3) (docs/model.md §4);
// the pair term and f_ij are in fourpop/sph/pair_terms.hpp, the per-particle R here.

#include "fourpop/sph/tensor.hpp"

namespace fourpop {

// R for a particle with stress σ (Pa) and density ρ; ε is numerics.tensile_epsilon.
SymmetricTensor3 artificial_stress(const SymmetricTensor3& stress, double density, double epsilon);

}  // namespace fourpop
