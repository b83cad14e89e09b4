// docs/model.md §4, the artificial stress R = Q diag(R_a) Qᵀ, R_a = −ε σ_a/ρ² for σ_a > 0: checked
// against stresses built from their principal frame, Q a random rotation. Tolerances are
// fractions of the largest |ε σ_a/ρ²|: 1e-12 for distinct principal stresses (the computation is
// exact up to round-off, ~1e-15); 1e-7 where two are equal or nearly so, because every closed-form
// solution of the characteristic cubic (this one and Eigen's) loses half the digits of a double
// root, errors of ~sqrt(1e-16) |σ|.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "fourpop/sph/artificial_stress.hpp"

namespace fourpop {
namespace {

using Matrix = std::array<std::array<double, 3>, 3>;

// A rotation from a unit quaternion.
Matrix rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  double w = g(rng), x = g(rng), y = g(rng), z = g(rng);
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

// Q diag(d) Qᵀ.
SymmetricTensor3 from_principal(const Matrix& q, const std::array<double, 3>& d) {
  auto entry = [&](int a, int b) {
    double sum = 0;
    for (int k = 0; k < 3; ++k) sum += q[a][k] * d[k] * q[b][k];
    return sum;
  };
  return {entry(0, 0), entry(1, 1), entry(2, 2), entry(0, 1), entry(0, 2), entry(1, 2)};
}

void expect_principal_form(const Matrix& q, const std::array<double, 3>& principal,
                           double relative_tolerance) {
  const double rho = 1200, epsilon = 0.25, scale = -epsilon / (rho * rho);
  std::array<double, 3> tensile{};
  double largest = 0;
  for (int a = 0; a < 3; ++a) {
    tensile[a] = scale * std::max(principal[a], 0.0);
    largest = std::max(largest, std::abs(scale * principal[a]));
  }
  const SymmetricTensor3 got = artificial_stress(from_principal(q, principal), rho, epsilon);
  const SymmetricTensor3 want = from_principal(q, tensile);
  const double tolerance = relative_tolerance * largest;
  EXPECT_NEAR(got.xx, want.xx, tolerance);
  EXPECT_NEAR(got.yy, want.yy, tolerance);
  EXPECT_NEAR(got.zz, want.zz, tolerance);
  EXPECT_NEAR(got.xy, want.xy, tolerance);
  EXPECT_NEAR(got.xz, want.xz, tolerance);
  EXPECT_NEAR(got.yz, want.yz, tolerance);
}

TEST(ArtificialStressTensor, TensilePrincipalStressesOnlyInTheirOwnDirections) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  for (int k = 0; k < 2000; ++k)
    expect_principal_form(rotation(rng), {u(rng), u(rng), u(rng)}, 1e-12);
}

TEST(ArtificialStressTensor, EqualAndNearlyEqualPrincipalStresses) {
  std::mt19937_64 rng(23);
  const std::array<std::array<double, 3>, 10> cases{{
      {500, 500, 500},      // isotropic tension: R = −ε σ/ρ²
      {-500, -500, -500},   // isotropic compression: R = 0
      {500, 500, -300},     // two equal tensile
      {500, -300, -300},    // one tensile, two equal compressive
      {1e-9, -1e-9, -800},  // two straddling zero
      {800, 1e-9, -1e-9},
      {300, 300 * (1 + 1e-13), -50},
      {300, -50, -50 * (1 + 1e-13)},
      {0, 0, 0},
      {1e4, 0, -1e4},
  }};
  for (const auto& principal : cases)
    for (int k = 0; k < 50; ++k) expect_principal_form(rotation(rng), principal, 1e-7);
}

// The principal stresses come from Newton's method on the Chebyshev cubic 4c³ − 3c = r, from a
// cubic fit of its largest root. Moving the middle principal stress from the smallest to the
// largest sweeps r = det(σ − mean I)/(2p³) over all of [−1, 1], so every start the fit gives is
// checked, to the 1e-12 of distinct principal stresses away from the ends (where two merge and
// the 1e-7 of a double root applies).
TEST(ArtificialStressTensor, PrincipalStressesAcrossTheWholeRangeOfTheCubic) {
  std::mt19937_64 rng(31);
  for (int k = 1; k < 400; ++k) {
    const double middle = -300 + 1100 * k / 400.0;  // from σ_3 = −300 to σ_1 = 800
    const bool apart = middle > -290 && middle < 790;
    expect_principal_form(rotation(rng), {800, middle, -300}, apart ? 1e-12 : 1e-7);
  }
}

// Definite stresses skip the cubic (Sylvester's criterion): R is then exactly 0 or exactly
// −(ε/ρ²) σ. A principal stress of either sign 10⁻¹⁰ or 10⁻¹² of the others, beside the criterion's
// margins, must still be resolved to the 1e-12 of the distinct case (it is 100 times that).
TEST(ArtificialStressTensor, DefiniteStressesExactlyAndSmallPrincipalStressesResolved) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(1.0, 1e4);
  const double rho = 1200, epsilon = 0.25;
  for (int k = 0; k < 500; ++k) {
    const Matrix q = rotation(rng);
    const SymmetricTensor3 compressed = from_principal(q, {-u(rng), -u(rng), -u(rng)});
    const SymmetricTensor3 zero = artificial_stress(compressed, rho, epsilon);
    EXPECT_EQ(zero.xx, 0.0);
    EXPECT_EQ(zero.yz, 0.0);
    const SymmetricTensor3 stretched = from_principal(q, {u(rng), u(rng), u(rng)});
    const SymmetricTensor3 all = artificial_stress(stretched, rho, epsilon);
    const SymmetricTensor3 want = stretched * (-epsilon / (rho * rho));
    EXPECT_EQ(all.xx, want.xx);
    EXPECT_EQ(all.xy, want.xy);
    EXPECT_EQ(all.yz, want.yz);
    for (double small : {1e-6, -1e-6, 1e-8, -1e-8}) {
      expect_principal_form(q, {-1e4, -3e3, small}, 1e-12);
      expect_principal_form(q, {1e4, 3e3, small}, 1e-12);
    }
  }
}

}  // namespace
}  // namespace fourpop
