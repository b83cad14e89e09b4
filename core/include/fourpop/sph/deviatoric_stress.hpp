#pragma once
// Hooke's law with the Jaumann rate and the von Mises limit (docs/model.md §2 and §3; Benz &
// Asphaug 1994). The deviator is stored by its five independent components; S_zz = −S_xx − S_yy.
#include <algorithm>
#include <cmath>

#include "fourpop/sph/tensor.hpp"

namespace fourpop {

// docs/model.md §2, dS/dt = 2μ(ε̇ − tr ε̇/3 I) + ΩS − SΩ with ε̇ = ½(∇v + ∇vᵀ), Ω = ½(∇v − ∇vᵀ).
// (Equal to the index form S_αγ R_βγ + S_βγ R_αγ with R = Ω.) The rotation term makes a stress
// carried by a rigid rotation v = ω × r co-rotate: S(t) = Q S0 Qᵀ with dQ/dt = Ω Q.
// `velocity_gradient` holds ∂v_a/∂x_b as t[a][b]; the result is trace-free up to round-off.
// ΩS − SΩ = ΩS + (ΩS)ᵀ, since (ΩS)ᵀ = SΩᵀ = −SΩ: the rotation term is symmetric.
constexpr SymmetricTensor3 jaumann_stress_rate(const Tensor3& velocity_gradient,
                                               const SymmetricTensor3& s,
                                               double shear_modulus) noexcept {
  const SymmetricTensor3 strain_rate = velocity_gradient.symmetric_part();
  const SymmetricTensor3 deviatoric = strain_rate.shifted(strain_rate.trace() / 3.0);
  return deviatoric * (2.0 * shear_modulus) +
         symmetrised(velocity_gradient.antisymmetric_part() * s);
}

// J2 = ½ S_αβ S_αβ (Benz & Asphaug 1994; the paper writes S_αβ S_αβ, docs/model.md §3 fixes ½).
constexpr double second_invariant(const SymmetricTensor3& s) noexcept {
  return 0.5 * s.contract(s);
}

// The largest eigenvalue of a traceless symmetric S (Pa), by the trigonometric form of its
// characteristic cubic λ³ − J2 λ − J3 = 0: λ₁ = 2 sqrt(J2/3) cos(θ/3), cos θ = (3√3/2) J3/J2^(3/2),
// J3 = det S. Bounded by sqrt(4 J2/3) (a uniaxial deviator); 0 for S = 0.
inline double largest_deviator_eigenvalue(const SymmetricTensor3& s) noexcept {
  const double j2 = second_invariant(s);
  if (!(j2 > 0)) return 0.0;
  const double j3 = s.determinant();
  const double c = std::clamp(1.5 * std::sqrt(3.0) * j3 / (j2 * std::sqrt(j2)), -1.0, 1.0);
  return 2.0 * std::sqrt(j2 / 3.0) * std::cos(std::acos(c) / 3.0);
}

// docs/model.md §3, von Mises: S → f S with the radial return f = min(Y / sqrt(3 J2), 1), which
// puts S on the yield surface sqrt(3 J2) = Y at any step size, or the paper's squared factor f =
// min(Y² / (3 J2), 1) (Benz & Asphaug 1994), its small-step limit, which over-corrects at finite
// steps (sqrt(3 J2) = 2Y ends at Y/2). An infinite Y (φ >= φ_max) or a zero deviator gives f = 1.
inline double von_mises_factor(double j2, double shear_strength,
                               bool radial_return = true) noexcept {
  if (!(j2 > 0) || std::isinf(shear_strength)) return 1.0;
  const double squared = shear_strength * shear_strength / (3.0 * j2);
  if (squared >= 1.0) return 1.0;
  return radial_return ? std::sqrt(squared) : squared;
}

}  // namespace fourpop
