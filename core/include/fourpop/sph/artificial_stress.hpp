#pragma once
// Monaghan (2000) artificial stress against the tensile instability (Gray, Monaghan & Swift 2001,
// eqs. 4.6–4.9), docs/model.md §4. Per particle R = Q diag(R_a) Qᵀ in the principal frame of σ with
// R_a = −ε σ_a / ρ² for tensile σ_a > 0 and 0 otherwise; the pair term is f_ij^n (R_i + R_j) with
// f_ij = W(r_ij) / W(Δp_ij), Δp_ij the pair-mean current spacing (m/ρ)^(1/3) (docs/model.md §4).

namespace fourpop {

// Symmetric 3x3 tensor, upper triangle.
struct SymmetricTensor {
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

// R for a particle with stress σ (Pa) and density ρ; ε is numerics.tensile_epsilon.
SymmetricTensor artificial_stress(const SymmetricTensor& stress, double density, double epsilon);

}  // namespace fourpop
