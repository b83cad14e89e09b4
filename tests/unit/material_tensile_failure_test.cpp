// Tensile failure (docs/model.md §3, "Tensile failure"), on one particle stretched and
// compressed again in small committed steps: off, the paper's model keeps p = T(φ) however far
// the dust expands; on, the dust carries T(φ) until its plastic expansion exceeds the failure
// strain, then neither tension nor shear, and compaction on Σ restores both.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fourpop/material/porosity_stress_update.hpp"
#include "fourpop/material/sirono_porosity.hpp"

namespace fourpop {
namespace {

const MaterialParameters kSio2 = material_preset(kDefaultMaterialPreset);

ParticleSet particle_at(double phi) {
  ParticleSet p;
  p.resize(1);
  const PorosityHistory start = initial_porosity_history(phi, kSio2);
  p.density[0] = phi * kSio2.matrix_density_kgpm3;
  p.mass[0] = 1e-3;
  p.history.reference_filling_factor[0] = start.reference_filling_factor;
  p.history.critical_compression[0] = start.critical_compression;
  p.history.critical_tension[0] = start.critical_tension;
  return p;
}

// One accepted step to φ: the trial update, then the committed one, with a shear stress set
// before it (well inside Y, so only failure can remove it).
MaterialDissipation step_to(ParticleSet& p, double phi, const MaterialUpdate& model) {
  const std::vector<double> density = p.density, pressure = p.pressure;
  p.density[0] = phi * kSio2.matrix_density_kgpm3;
  p.sxy[0] = 20.0;
  update_pressure_and_yield(p, model, {}, false, 1);
  const StepStart start{density, pressure};
  MaterialDissipation lost;
  update_pressure_and_yield(p, model, {}, true, 1, nullptr, &start, &lost);
  return lost;
}

TEST(TensileFailure, OffTheDustKeepsItsTensileStrengthHoweverFarItExpands) {
  const MaterialUpdate model(kSio2, VonMisesRule::radial_return);
  ParticleSet p = particle_at(0.35);
  for (double phi = 0.35; phi > 0.25; phi -= 0.0005) step_to(p, phi, model);
  // On T(φ) (docs/model.md §3): the tensile branch to the round-off of its reset.
  EXPECT_NEAR(p.pressure[0], tensile_strength(p.density[0] / kSio2.matrix_density_kgpm3, kSio2),
              1e-9 * 2000);
  EXPECT_EQ(p.sxy[0], 20.0);
  EXPECT_EQ(p.history.tensile_plastic_strain[0], 0.0);  // not tracked without failure
}

TEST(TensileFailure, FailedDustCarriesNoTensionNorShearUntilCompactedAgain) {
  const double failure_strain = 0.02;
  const MaterialUpdate model(kSio2, VonMisesRule::radial_return, TensileFailureCriterion::expansion,
                             failure_strain);
  ParticleSet p = particle_at(0.35);
  const double onset = branch_history(0.35, kSio2).critical_tension;  // φc− ≈ 0.3446
  double phi = 0.35;
  // Stretched to just short of the failure strain past the onset of yield: still on T(φ).
  const double before = onset * std::exp(-0.9 * failure_strain);
  for (; phi > before; phi -= 0.0002) step_to(p, phi, model);
  EXPECT_NEAR(p.pressure[0], tensile_strength(p.density[0] / kSio2.matrix_density_kgpm3, kSio2),
              1e-9 * 2000);
  EXPECT_GT(p.history.tensile_plastic_strain[0], 0.8 * failure_strain);
  EXPECT_LT(p.history.tensile_plastic_strain[0], failure_strain);
  EXPECT_EQ(p.sxy[0], 20.0);
  // Past it: no tension and no shear, and the branch follows the dust (φ0′ = φ).
  const double after = onset * std::exp(-1.2 * failure_strain);
  for (; phi > after; phi -= 0.0002) step_to(p, phi, model);
  EXPECT_GT(p.history.tensile_plastic_strain[0], failure_strain);
  EXPECT_EQ(p.pressure[0], 0.0);
  EXPECT_EQ(p.sxy[0], 0.0);
  EXPECT_DOUBLE_EQ(p.history.reference_filling_factor[0],
                   p.density[0] / kSio2.matrix_density_kgpm3);
  const double loose = p.history.reference_filling_factor[0];
  // Compressed a little: elastic on the new branch, p = K(φ0′)(φ/φ0′ − 1) > 0, still no shear.
  step_to(p, loose * 1.001, model);
  EXPECT_NEAR(p.pressure[0], elastic_pressure(loose * 1.001, loose, kSio2), 1e-9);
  EXPECT_GT(p.pressure[0], 0.0);
  EXPECT_EQ(p.sxy[0], 0.0);
  // Compacted on Σ: strength restored, the shear stress kept.
  for (phi = loose * 1.001; phi < loose * 1.03; phi += 0.0002) step_to(p, phi, model);
  EXPECT_EQ(p.history.tensile_plastic_strain[0], 0.0);
  EXPECT_NEAR(p.pressure[0], compressive_strength(p.density[0] / kSio2.matrix_density_kgpm3, kSio2),
              1e-6);
  EXPECT_EQ(p.sxy[0], 20.0);
}

// Healing `closure`: compaction takes its own strain off the tensile plastic strain, so failed
// dust stays failed (no tension, no shear) while compacted by less than its strain past ε_f
// (which includes the elastic stretch its branch gave up on failing, φ0′ → φ), and heals once
// compacted by more.
TEST(TensileFailure, WithClosureHealingFailedDustHealsOnlyOnceItsCrackIsClosed) {
  const double failure_strain = 0.02;
  const MaterialUpdate model(kSio2, VonMisesRule::radial_return, TensileFailureCriterion::expansion,
                             failure_strain, TensileFailureHealing::closure);
  ParticleSet p = particle_at(0.35);
  const double onset = branch_history(0.35, kSio2).critical_tension;
  double phi = 0.35;
  for (; phi > onset * std::exp(-1.5 * failure_strain); phi -= 0.0002) step_to(p, phi, model);
  const double opened = p.history.tensile_plastic_strain[0];
  ASSERT_TRUE(has_failed_in_tension(opened, model));
  const double past = opened - failure_strain;
  const double loose = p.history.reference_filling_factor[0];
  const auto compacted = [&] { return std::log(p.history.reference_filling_factor[0] / loose); };
  // Compacted on Σ by half its strain past ε_f: still failed, its strain down by that much.
  for (phi = loose * 1.001; compacted() < 0.5 * past; phi += 0.0001) step_to(p, phi, model);
  EXPECT_NEAR(p.history.tensile_plastic_strain[0], opened - compacted(), 1e-9);
  EXPECT_TRUE(has_failed_in_tension(p.history.tensile_plastic_strain[0], model));
  EXPECT_EQ(p.sxy[0], 0.0);
  // Compacted past it: healed, the shear stress kept, the strain before failure left.
  for (; compacted() < past + 0.1 * failure_strain; phi += 0.0001) step_to(p, phi, model);
  EXPECT_FALSE(has_failed_in_tension(p.history.tensile_plastic_strain[0], model));
  EXPECT_GT(p.history.tensile_plastic_strain[0], 0.5 * failure_strain);
  EXPECT_EQ(p.sxy[0], 20.0);
}

// The crack band (docs/model.md §3): ε_f = δ_f / h unless a fixed strain is given, so a run at
// half the spacing fails at twice the strain and the work per crack area, ≈ |T| ε_f h, stays.
TEST(TensileFailure, TheFailureStrainIsTheOpeningOverTheSmoothingLengthUnlessFixed) {
  Numerics n;
  n.tensile_failure_opening_m = 1e-4;
  EXPECT_DOUBLE_EQ(resolved_tensile_failure_strain(n, 0.01), 0.01);
  EXPECT_DOUBLE_EQ(resolved_tensile_failure_strain(n, 0.005), 0.02);
  n.tensile_failure_strain = 0.03;
  EXPECT_EQ(resolved_tensile_failure_strain(n, 0.005), 0.03);
}

// Failed dust spread below φ_min (a cloud) keeps the branch of φ_min, the loosest packing Σ(φ)
// describes: recompressed past φ_min it meets K(φ_min) = 1.8 kPa, not the vanishing modulus of a
// branch through the cloud's own φ.
TEST(TensileFailure, FailedDustSpreadBelowTheLoosestPackingKeepsItsBranch) {
  const MaterialUpdate model(kSio2, VonMisesRule::radial_return, TensileFailureCriterion::expansion,
                             0.01);
  ParticleSet p = particle_at(0.35);
  double phi = 0.35;
  MaterialDissipation lost;
  for (; phi > 0.05; phi *= 0.995) lost += step_to(p, phi, model);
  EXPECT_TRUE(has_failed_in_tension(p.history.tensile_plastic_strain[0], model));
  EXPECT_EQ(p.pressure[0], 0.0);
  EXPECT_DOUBLE_EQ(p.history.reference_filling_factor[0], kSio2.filling_factor_min);
  // No tension did work on the cloud, so it stores nothing, and the expansion channel (the
  // work the tension did less what it stored) dissipated what the dust had stored before it
  // failed: positive.
  EXPECT_EQ(stored_elastic_energy(p, kSio2), 0.0);
  EXPECT_GT(lost.expansion_j, 0.0);
  step_to(p, 1.0002 * kSio2.filling_factor_min, model);  // inside its elastic window
  EXPECT_NEAR(p.pressure[0],
              elastic_pressure(1.0002 * kSio2.filling_factor_min, kSio2.filling_factor_min, kSio2),
              1e-9);
  EXPECT_GT(p.pressure[0], 0.3);  // K(0.12) · 2e-4 = 0.37 Pa
}

// ε_f = 0 is brittle: the first plastic expansion fails the dust, but the unstretched body,
// with no plastic strain at all, has not failed.
TEST(TensileFailure, ZeroFailureStrainIsBrittleAndANewBodyIsWhole) {
  const MaterialUpdate model(kSio2, VonMisesRule::radial_return, TensileFailureCriterion::expansion,
                             0.0);
  ParticleSet p = particle_at(0.35);
  step_to(p, 0.35, model);
  EXPECT_FALSE(has_failed_in_tension(p.history.tensile_plastic_strain[0], model));
  EXPECT_EQ(p.sxy[0], 20.0);
  const double onset = branch_history(0.35, kSio2).critical_tension;
  double phi = 0.35;
  for (; phi > onset; phi -= 0.0002) step_to(p, phi, model);
  step_to(p, phi - 0.0002, model);
  EXPECT_TRUE(has_failed_in_tension(p.history.tensile_plastic_strain[0], model));
  EXPECT_EQ(p.sxy[0], 0.0);
}

// Rankine (criterion principal_stress): elastic dust whose mean stress is still inside T(φ) but
// whose largest principal stress −p + λ₁(S) reaches |T(φ)| fails; with the expansion criterion
// alone the same state stays whole.
TEST(TensileFailure, ThePrincipalStressCriterionFailsDustTheMeanStressWouldKeep) {
  for (const auto criterion :
       {TensileFailureCriterion::expansion, TensileFailureCriterion::principal_stress}) {
    const MaterialUpdate model(kSio2, VonMisesRule::radial_return, criterion, 0.01);
    ParticleSet p = particle_at(0.35);
    const double phi = 0.3449;  // elastic: just inside φc− ≈ 0.3446, p ≈ 0.95 T
    const double strength = -tensile_strength(phi, kSio2);
    const std::vector<double> density = p.density, pressure = p.pressure;
    p.density[0] = phi * kSio2.matrix_density_kgpm3;
    // A uniaxial deviator diag(2s, −s, −s) with λ₁ = 2s = 0.1 |T|, inside Y (sqrt(3 J2) = 3s).
    p.sxx[0] = 0.1 * strength, p.syy[0] = -0.05 * strength;
    ASSERT_LT(3 * 0.05 * strength, shear_strength(phi, kSio2));
    const StepStart start{density, pressure};
    MaterialDissipation lost;
    update_pressure_and_yield(p, model, {}, true, 1, nullptr, &start, &lost);
    ASSERT_GT(-p.pressure[0], 0.9 * strength);  // −p + λ₁ > |T| > −p
    ASSERT_LT(-p.pressure[0], strength);
    EXPECT_EQ(has_failed_in_tension(p.history.tensile_plastic_strain[0], model),
              criterion == TensileFailureCriterion::principal_stress);
  }
}

}  // namespace
}  // namespace fourpop
