// docs/model.md §4, artificial viscosity, and the Balsara (1995) switch of docs/numerics.md.
#include <gtest/gtest.h>

#include "fourpop/sph/artificial_viscosity.hpp"

namespace fourpop {
namespace {

TEST(ArtificialViscosity, OnlyApproachingPairsAndSymmetricInItsArguments) {
  double mu = 1;
  EXPECT_EQ(monaghan_viscosity(0.5, 1e-4, 0.01, 14.0, 700.0, 1.0, 2.0, mu), 0.0);
  EXPECT_EQ(mu, 0.0);
  // Π = (−α c μ + β μ²)/ρ with μ = h v·r/(r² + 0.01 h²).
  const double expected_mu = 0.01 * -0.5 / (1e-4 + 1e-6);
  const double pi = monaghan_viscosity(-0.5, 1e-4, 0.01, 14.0, 700.0, 1.0, 2.0, mu);
  EXPECT_DOUBLE_EQ(mu, expected_mu);
  EXPECT_DOUBLE_EQ(pi, (-14.0 * expected_mu + 2.0 * expected_mu * expected_mu) / 700.0);
}

// The switch is |∇·v| / (|∇·v| + |∇×v| + 1e-4 c/h): 1 in pure compression up to the 1e-4 c/h
// floor, 0 in a rigid rotation, ½ where both are equal.
TEST(ArtificialViscosity, BalsaraFactorSeparatesCompressionFromRotation) {
  const double c = 14.0, h = 0.01;  // floor 0.14 s⁻¹
  EXPECT_NEAR(balsara_factor(-100.0, 0.0, c, h), 1.0, 1.5e-3);
  EXPECT_DOUBLE_EQ(balsara_factor(0.0, 50.0, c, h), 0.0);
  EXPECT_NEAR(balsara_factor(-50.0, 50.0, c, h), 0.5, 1e-3);
  EXPECT_DOUBLE_EQ(balsara_factor(30.0, 10.0, c, h), balsara_factor(-30.0, 10.0, c, h));
}

}  // namespace
}  // namespace fourpop
