// docs/model.md §4, artificial viscosity, and the Balsara (1995) switch of docs/numerics.md.
#include <gtest/gtest.h>

#include <cmath>

#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/sph/balsara_switch.hpp"
#include "fourpop/sph/pair_terms.hpp"
#include "fourpop/sph/particle_terms.hpp"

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

// The signal speeds of docs/model.md §4 at φ = 0.35 on the initial branch (φc+ ≈ 0.3507): c_l,
// sqrt(K/ρ) = 13.80 m/s (docs/model.md §3 table), and on the compaction branch the plastic
// speed sqrt(dΣ/dρ) = sqrt(Σ'(φ)/ρ_s), far slower at this φ.
TEST(ArtificialViscosity, SignalSpeedsAreLongitudinalBulkAndPlasticOnTheCompactionBranch) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const double phi = 0.35, rho = phi * m.matrix_density_kgpm3;
  const double k = bulk_modulus(phi, m), c_l = std::sqrt((k + 4 * shear_modulus(phi, m) / 3) / rho);
  const double elastic_branch = branch_history(phi, m).critical_compression;  // φc+ > φ
  SphOptions options;
  EXPECT_EQ(
      viscosity_signal_speed(rho, on_compaction_curve(phi, elastic_branch), k, c_l, options, m),
      c_l);
  options.viscosity_signal_speed = ViscositySignalSpeed::bulk;
  EXPECT_NEAR(
      viscosity_signal_speed(rho, on_compaction_curve(phi, elastic_branch), k, c_l, options, m),
      13.80, 0.005);
  options.viscosity_signal_speed = ViscositySignalSpeed::plastic;
  // Elastic: the bulk speed.
  EXPECT_NEAR(
      viscosity_signal_speed(rho, on_compaction_curve(phi, elastic_branch), k, c_l, options, m),
      13.80, 0.005);
  // On Σ (the state sits at its own φc+).
  const double plastic = std::sqrt(compressive_strength_slope(phi, m) / m.matrix_density_kgpm3);
  EXPECT_DOUBLE_EQ(viscosity_signal_speed(rho, on_compaction_curve(phi, phi), k, c_l, options, m),
                   plastic);
  EXPECT_LT(plastic, 0.2 * 13.80);
}

}  // namespace
}  // namespace fourpop
