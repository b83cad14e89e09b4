#pragma once
// The pair terms of solid-body SPH (docs/model.md §4), each written once as a small inline
// function with its equation: the kernel gradient of a pair, the velocity-gradient (and so the
// continuity) term, the momentum term (σ_i/ρ_i² + σ_j/ρ_j²)·∇W, the Monaghan (1992) artificial
// viscosity Π_ij and the Monaghan (2000) artificial stress f_ij^n (R_i + R_j). The integrator's
// SIMD lane loop (core/src/sph/solid_body_rates.cpp) and the tests' brute-force reference
// (tests/support/reference_sph_rates.hpp) both call these, so a change to a term is made here.
//
// Conventions: the pair is seen from particle i; r_ij = x_i − x_j (`d`), v_ij = v_i − v_j (`dv`),
// h the smoothing length (half the support), h̄_ij = (h_i + h_j)/2. Every function is branch-free
// (selects only) and always inlined, so that a `#pragma omp simd` loop over pairs still
// vectorises. Every pair quantity is symmetric in i and j (pair means, v_ij·r_ij, sums of the two
// particles' tensors), so j's row forms exactly the opposite of i's pair vector and the pair
// force is antisymmetric (docs/numerics.md, "One pair pass"). The order of each expression is the
// one the integrator has always used: reassociating one changes its results at round-off, which
// the golden test (tests/regression/sph_golden_collision_test.cpp) would show.
#include <cmath>

#include "fourpop/sph/tensor.hpp"

namespace fourpop {

// A vector of one pair (r_ij, v_ij, or one term of dv_i/dt), by named component. Pair terms take
// and return it, and their tensors, BY VALUE: an aggregate whose address is taken inside a
// `#pragma omp simd` loop becomes a per-lane array in memory, and the loop no longer vectorises.
struct PairVector {
  double x, y, z;
};

// The pair mean (a_i + a_j)/2 of h, c̄, ρ, Δp and the Balsara factor (docs/model.md §4).
[[gnu::always_inline]] constexpr double pair_mean(double a_i, double a_j) noexcept {
  return 0.5 * (a_i + a_j);
}

// a·b, summed x, y, z in that order (r_ij² = r_ij·r_ij, and the viscosity's v_ij·r_ij).
[[gnu::always_inline]] constexpr double pair_dot(PairVector a, PairVector b) noexcept {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// The kernel of one pair at h̄_ij: whether it lies inside the support, h̄, 1/h̄, q = r/h̄, and the
// gradient factor F with ∇_i W_ij = F r_ij (F = (dW/dr)/r, docs/model.md §4).
struct PairKernel {
  bool inside;
  double h, inv_h, q, gradient;
};

// The kernel of a pair at squared distance r2 = r_ij². Outside the support |r_ij| < 2 h̄ (the cell
// list's own test, r² < (support_factor/2 · (h_i + h_j))², `half_support` = support_factor/2)
// a pair adds nothing: F = 0, so the skin pairs of a Verlet list contribute exactly zero.
// F = norm/h̄⁵ · (dw/dq)/q at q = r/h̄ (the kernel's shape_slope_over_q).
template <class K>
[[gnu::always_inline]] inline PairKernel pair_kernel(double r2, double h_i, double h_j,
                                                     double half_support) noexcept {
  const double support = half_support * (h_i + h_j);
  PairKernel k;
  k.inside = r2 < support * support;
  k.h = pair_mean(h_i, h_j);
  k.inv_h = 1.0 / k.h;
  k.q = std::sqrt(r2) * k.inv_h;
  const double inv_h2 = k.inv_h * k.inv_h;
  k.gradient = k.inside ? K::norm * inv_h2 * inv_h2 * k.inv_h * K::shape_slope_over_q(k.q) : 0.0;
  return k;
}

// The velocity-gradient pair term, docs/model.md §4:
//   (∂v_a/∂x_b)_i = Σ_j (m_j/ρ_j)(v_j − v_i)_a ∂_b W_ij = Σ_j −(m_j/ρ_j) F (v_ij)_a (r_ij)_b,
// with `volume_j` = m_j/ρ_j. Its trace is the continuity pair term (continuity_rate below).
[[gnu::always_inline]] inline Tensor3 velocity_gradient_term(double volume_j, double gradient,
                                                             PairVector dv, PairVector d) noexcept {
  const double s = -volume_j * gradient;  // v_ij = −(v_j − v_i) carries the sign
  return {{{s * dv.x * d.x, s * dv.x * d.y, s * dv.x * d.z},
           {s * dv.y * d.x, s * dv.y * d.y, s * dv.y * d.z},
           {s * dv.z * d.x, s * dv.z * d.y, s * dv.z * d.z}}};
}

// The kernel-gradient correction's moment of a pair, docs/model.md §4 (Randles & Libersky 1996;
// Bonet & Lok 1999):
//   B_i = Σ_j (m_j/ρ_j) (x_j − x_i) ⊗ ∇_i W_ij = Σ_j −(m_j/ρ_j) F r_ij ⊗ r_ij,
// symmetric, about I inside a body. With L_i = B_i⁻¹ (kernel_gradient_correction.hpp) the
// corrected ∇v_i = (Σ_j velocity_gradient_term) · L_i is exact for a linear velocity field, at
// a free surface or a contact too, where the uncorrected sum misses the absent neighbours.
[[gnu::always_inline]] inline SymmetricTensor3 kernel_moment_term(double volume_j, double gradient,
                                                                  PairVector d) noexcept {
  const double s = -volume_j * gradient;
  return {s * d.x * d.x, s * d.y * d.y, s * d.z * d.z, s * d.x * d.y, s * d.x * d.z, s * d.y * d.z};
}

// Continuity, docs/model.md §4: dρ_i/dt = ρ_i Σ_j (m_j/ρ_j) v_ij·∇_i W_ij = −ρ_i tr(∇v)_i, the
// trace of the summed velocity-gradient terms (never a kernel sum).
[[gnu::always_inline]] constexpr double continuity_rate(double density,
                                                        Tensor3 velocity_gradient) noexcept {
  return -density * velocity_gradient.trace();
}

// weight · (A_i + A_j)·r_ij for symmetric A: the shape of the stress and artificial-stress terms.
[[gnu::always_inline]] inline PairVector symmetric_pair_product(double weight, SymmetricTensor3 a_i,
                                                                SymmetricTensor3 a_j,
                                                                PairVector d) noexcept {
  const SymmetricTensor3 t = a_i + a_j;
  return {weight * (t.xx * d.x + t.xy * d.y + t.xz * d.z),
          weight * (t.xy * d.x + t.yy * d.y + t.yz * d.z),
          weight * (t.xz * d.x + t.yz * d.y + t.zz * d.z)};
}

// The stress part of the momentum equation, docs/model.md §4:
//   (dv_i/dt)_σ = Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j²)·∇_i W_ij = Σ_j m_j F (σ_i/ρ_i² + σ_j/ρ_j²)·r_ij,
// σ = −p I + S (docs/model.md §2). `mass_gradient` = m_j F, `stress_i` = σ_i/ρ_i².
[[gnu::always_inline]] inline PairVector momentum_stress_term(double mass_gradient,
                                                              SymmetricTensor3 stress_i,
                                                              SymmetricTensor3 stress_j,
                                                              PairVector d) noexcept {
  return symmetric_pair_product(mass_gradient, stress_i, stress_j, d);
}

// The stress part of the momentum equation with the kernel-gradient correction, docs/model.md §4
// (Bonet & Lok 1999): each particle's side of the pair uses its own corrected gradient,
// L_i ∇_i W_ij = F L_i r_ij and L_j ∇_j W_ji = −F L_j r_ij, so
//   (dv_i/dt)_σ = Σ_j m_j (σ_i/ρ_i² L_i ∇_i W_ij − σ_j/ρ_j² L_j ∇_j W_ji)
//               = Σ_j m_j F (M_i + M_j)·r_ij,   M = σ/ρ² L (a general tensor),
// still antisymmetric in the pair (momentum exact), and its power Σ_i m_i v_i·a_i is the
// corrected ∇v's stress power −Σ_i V_i σ_i:∇v_i wherever neighbours share ρ (docs/physics.md,
// energy channels). `mass_gradient` = m_j F.
[[gnu::always_inline]] inline PairVector corrected_momentum_stress_term(double mass_gradient,
                                                                        Tensor3 m_i, Tensor3 m_j,
                                                                        PairVector d) noexcept {
  const Tensor3 t = m_i + m_j;
  return {mass_gradient * (t.t[0][0] * d.x + t.t[0][1] * d.y + t.t[0][2] * d.z),
          mass_gradient * (t.t[1][0] * d.x + t.t[1][1] * d.y + t.t[1][2] * d.z),
          mass_gradient * (t.t[2][0] * d.x + t.t[2][1] * d.y + t.t[2][2] * d.z)};
}

// Monaghan (1992) artificial viscosity, docs/model.md §4, only for approaching pairs:
//   μ_ij = h̄ v_ij·r_ij / (r_ij² + 0.01 h̄²)  (v_ij·r_ij < 0, else μ_ij = 0),
//   Π_ij = (−α c̄_ij μ_ij + β μ_ij²) / ρ̄_ij,
// with `approach` = v_ij·r_ij, h̄, the signal speed c̄_ij = (c̄_i + c̄_j)/2 (each particle's c̄ from
// viscosity_signal_speed, numerics.viscosity_signal_speed) and ρ̄_ij. Zero for receding pairs.
// `mu` returns μ_ij (for the time-step limit). Every argument is symmetric in i and j, so
// Π_ij = Π_ji bit for bit.
[[gnu::always_inline]] inline double monaghan_viscosity(double approach, double r2, double h,
                                                        double sound_speed, double density,
                                                        double alpha, double beta,
                                                        double& mu) noexcept {
  // A select rather than an early return, so that SIMD pair loops stay branch-free.
  mu = approach < 0 ? h * approach / (r2 + 0.01 * h * h) : 0.0;
  return (-alpha * sound_speed * mu + beta * mu * mu) / density;
}

// The viscous part of the momentum equation, docs/model.md §4:
//   (dv_i/dt)_Π = −Σ_j m_j Π_ij ∇_i W_ij = −Σ_j m_j F Π_ij r_ij,
// `mass_gradient` = m_j F, `viscosity` = Π_ij (scaled by the pair-mean Balsara factor when the
// switch is on).
[[gnu::always_inline]] inline PairVector viscosity_term(double mass_gradient, double viscosity,
                                                        PairVector d) noexcept {
  const double v = mass_gradient * viscosity;
  return {-(v * d.x), -(v * d.y), -(v * d.z)};
}

// The reference q_ref = Δp_ij/h̄ of the pair weight f_ij = w(q)/w(q_ref), capped at 1. Dust
// expanded below φ ≈ 0.2 (at h = 1.2 Δx, from φ 0.35) has a mean spacing beyond h, and as it
// nears the support 2h, w(q_ref) → 0 and f_ij⁴ diverges: a failed particle spread to φ = 0.04
// next to dust in tension got f⁴ ≈ 10⁷ and 23 km/s. Denser dust is unaffected.
[[gnu::always_inline]] constexpr double artificial_stress_reference_q(
    double mean_spacing_over_h) noexcept {
  return mean_spacing_over_h < 1.0 ? mean_spacing_over_h : 1.0;
}

// The artificial stress's pair ratio, docs/model.md §4 (Monaghan 2000; Gray, Monaghan & Swift
// 2001): f_ij = W(r_ij)/W(Δp_ij) = w(q)/w(Δp_ij/h̄) with Δp_ij the pair-mean current spacing
// (m/ρ)^(1/3), not the initial Δx. Where the mean spacing lies beyond the support (w(q_ref) = 0)
// no weight can be formed and f_ij = 0. The term's weight is f_ij^n (artificial_stress_term).
template <class K>
[[gnu::always_inline]] inline double artificial_stress_ratio(double q, double mean_spacing,
                                                             double inv_h) noexcept {
  const double reference = K::shape(artificial_stress_reference_q(mean_spacing * inv_h));
  return reference > 0 ? K::shape(q) / reference : 0.0;
}

// f_ij^n: for the default n = 4 by two squarings (which vectorise), else std::pow (a scalar call
// per pair).
template <bool kExponentFour>
[[gnu::always_inline]] inline double artificial_stress_power(double ratio,
                                                             double exponent) noexcept {
  if constexpr (kExponentFour) {
    const double ratio2 = ratio * ratio;
    return ratio2 * ratio2;
  } else {
    return std::pow(ratio, exponent);
  }
}

// The artificial-stress part of the momentum equation, docs/model.md §4 (Monaghan 2000):
//   (dv_i/dt)_R = Σ_j m_j f_ij^n (R_i + R_j)·∇_i W_ij = Σ_j m_j F f_ij^n (R_i + R_j)·r_ij,
// `weight` = m_j F f_ij^n, R the particles' artificial stresses (particle_artificial_stress). A
// pair with R_i = R_j = 0 (both compressed) adds exactly zero.
[[gnu::always_inline]] inline PairVector artificial_stress_term(double weight, SymmetricTensor3 r_i,
                                                                SymmetricTensor3 r_j,
                                                                PairVector d) noexcept {
  return symmetric_pair_product(weight, r_i, r_j, d);
}

}  // namespace fourpop
