// The pair terms of docs/model.md §4 (fourpop/sph/pair_terms.hpp), one by one: the kernel's
// support test and gradient, the ∇v term on a linear velocity field, the antisymmetry of every
// momentum term bit for bit (the pair force j's row forms is exactly the opposite of i's), the
// viscosity's approaching test, and the artificial stress's weight at the current spacing.
#include <gtest/gtest.h>

#include <cmath>

#include "fourpop/kernel/smoothing_kernel.hpp"
#include "fourpop/sph/pair_terms.hpp"

namespace fourpop {
namespace {

PairVector negated(PairVector v) {
  return {-v.x, -v.y, -v.z};
}

void expect_opposite(PairVector a, PairVector b) {
  EXPECT_EQ(a.x, -b.x);
  EXPECT_EQ(a.y, -b.y);
  EXPECT_EQ(a.z, -b.z);
}

TEST(PairTerms, KernelGradientMatchesTheKernelInsideTheSupportAndIsZeroOutside) {
  const double hi = 1.0e-3, hj = 1.4e-3, h = 0.5 * (hi + hj);
  for (double r : {0.1 * h, 0.9 * h, 1.5 * h, 1.99 * h}) {
    const PairKernel k = pair_kernel<CubicSpline>(r * r, hi, hj, 1.0);
    EXPECT_TRUE(k.inside) << r / h;
    EXPECT_EQ(k.h, h);
    EXPECT_NEAR(k.q, r / h, 1e-15);
    EXPECT_NEAR(k.gradient, kernel_gradient_factor<CubicSpline>(r, h),
                1e-12 * std::abs(kernel_gradient_factor<CubicSpline>(r, h)));
    EXPECT_LT(k.gradient, 0.0);  // W decreases outwards
  }
  // A skin pair beyond 2 h̄ contributes exactly zero.
  const PairKernel outside = pair_kernel<WendlandC2>(4.2 * h * h * 1.01, hi, hj, 1.0);
  EXPECT_FALSE(outside.inside);
  EXPECT_EQ(outside.gradient, 0.0);
}

// For v = A x, each pair's term is −(m_j/ρ_j) F (A r_ij)_a (r_ij)_b: the term of a linear field.
TEST(PairTerms, VelocityGradientTermAndContinuity) {
  const PairVector d{1e-3, -2e-3, 0.5e-3};
  const double a[3][3] = {{1, 2, 0}, {0, -3, 1}, {4, 0, 2}};
  const PairVector dv{a[0][0] * d.x + a[0][1] * d.y + a[0][2] * d.z,
                      a[1][0] * d.x + a[1][1] * d.y + a[1][2] * d.z,
                      a[2][0] * d.x + a[2][1] * d.y + a[2][2] * d.z};
  const double volume = 2e-9, gradient = -3e12;
  const Tensor3 g = velocity_gradient_term(volume, gradient, dv, d);
  const double dd[3] = {d.x, d.y, d.z}, v[3] = {dv.x, dv.y, dv.z};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(g.t[i][j], -volume * gradient * v[i] * dd[j],
                  1e-15 * std::abs(volume * gradient));
  // dρ/dt = −ρ tr(∇v): the pair term's trace is (m_j/ρ_j) v_ij·∇_i W_ij.
  EXPECT_NEAR(continuity_rate(500.0, g),
              500.0 * volume * gradient * (dv.x * d.x + dv.y * d.y + dv.z * d.z),
              1e-12 * std::abs(500.0 * volume * gradient * 1e-5));
}

// The symmetric pair quantities make j's term the exact negative of i's, bit for bit, so the
// pair pass conserves linear momentum to round-off of the masses.
TEST(PairTerms, MomentumTermsAreAntisymmetricBitForBit) {
  const PairVector d{1.1e-3, -0.7e-3, 0.3e-3};
  const SymmetricTensor3 si{-3e2, 1e2, 5e1, 7e1, -2e1, 3e1}, sj{1e2, -4e2, 2e2, -3e1, 6e1, -1e1};
  const double mass_gradient = 1.7e3;
  expect_opposite(momentum_stress_term(mass_gradient, si, sj, d),
                  momentum_stress_term(mass_gradient, sj, si, negated(d)));
  expect_opposite(artificial_stress_term(0.3 * mass_gradient, si, sj, d),
                  artificial_stress_term(0.3 * mass_gradient, sj, si, negated(d)));
  double mu;
  const double pi = monaghan_viscosity(-0.4e-3, pair_dot(d, d), 1.2e-3, 20.0, 600.0, 1, 2, mu);
  EXPECT_GT(pi, 0.0);
  expect_opposite(viscosity_term(mass_gradient, pi, d),
                  viscosity_term(mass_gradient, pi, negated(d)));
}

TEST(PairTerms, ViscosityOnlyForApproachingPairs) {
  double mu = 1;
  EXPECT_EQ(monaghan_viscosity(0.2, 1e-6, 1e-3, 20.0, 600.0, 1, 2, mu), 0.0);
  EXPECT_EQ(mu, 0.0);
  const double pi = monaghan_viscosity(-0.2e-3, 1e-6, 1e-3, 20.0, 600.0, 1, 2, mu);
  const double expected_mu = 1e-3 * -0.2e-3 / (1e-6 + 0.01 * 1e-6);
  EXPECT_DOUBLE_EQ(mu, expected_mu);
  EXPECT_DOUBLE_EQ(pi, (-20.0 * expected_mu + 2 * expected_mu * expected_mu) / 600.0);
}

// f_ij = w(q)/w(Δp/h̄) is 1 at the pair's mean spacing, f⁴ by squarings equals pow(f, 4), and a
// mean spacing beyond the support (capped at q_ref = 1) still gives a finite weight.
TEST(PairTerms, ArtificialStressWeight) {
  const double h = 1.2e-3, spacing = 1e-3;
  const double at_spacing = artificial_stress_ratio<CubicSpline>(spacing / h, spacing, 1 / h);
  EXPECT_NEAR(at_spacing, 1.0, 1e-14);
  const double ratio = artificial_stress_ratio<CubicSpline>(0.6, spacing, 1 / h);
  EXPECT_GT(ratio, 1.0);  // closer than the spacing: a larger weight
  EXPECT_NEAR(artificial_stress_power<true>(ratio, 4.0), artificial_stress_power<false>(ratio, 4.0),
              1e-14 * std::pow(ratio, 4));
  EXPECT_TRUE(std::isfinite(artificial_stress_ratio<CubicSpline>(0.5, 5 * h, 1 / h)));
}

}  // namespace
}  // namespace fourpop
