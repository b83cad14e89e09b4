// docs/model.md §3 and §9 (material): the calibrated SiO2 porosity model.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "fourpop/error.hpp"
#include "fourpop/material/sirono_porosity.hpp"

namespace fourpop {
namespace {

const MaterialParameters kSio2 = material_preset(kDefaultMaterialPreset);
const CompactionLimit kDenseEnd = compaction_limit(kSio2);

// The table of docs/model.md §3 quotes 4 significant figures (3 where it prints 3), so the relative
// tolerance is half a unit in the last quoted digit.
void expect_sig_figs(double actual, double quoted, int figures) {
  const double tolerance =
      0.5 * std::pow(10.0, std::floor(std::log10(std::abs(quoted))) - figures + 1);
  EXPECT_NEAR(actual, quoted, tolerance) << "quoted " << quoted;
}

struct ReferenceRow {
  double phi, k, sigma, t, y, wave_speed;
  int sigma_figures, y_figures;
};

TEST(SironoPorosity, ReferenceTable) {
  const ReferenceRow rows[] = {
      {0.15, 4500, 7.425, -1052, 88.4, 3.87, 4, 3},
      {0.20, 1.422e4, 32.45, -1247, 201, 5.96, 4, 3},
      {0.30, 7.20e4, 144.1, -1754, 503, 10.95, 4, 3},
      {0.35, 1.334e5, 260.0, -2080, 735, 13.80, 4, 3},
      {0.40, 2.276e5, 469.1, -2466, 1076, 16.87, 4, 4},
      {0.50, 5.556e5, 2083, -3467, 2688, 23.57, 4, 4},
  };
  for (const auto& row : rows) {
    SCOPED_TRACE(row.phi);
    const double k = bulk_modulus(row.phi, kSio2);
    expect_sig_figs(k, row.k, row.k == 7.20e4 ? 3 : 4);
    expect_sig_figs(compressive_strength(row.phi, kSio2), row.sigma, row.sigma_figures);
    expect_sig_figs(tensile_strength(row.phi, kSio2), row.t, 4);
    expect_sig_figs(shear_strength(row.phi, kSio2), row.y, row.y_figures);
    const double rho = row.phi * kSio2.matrix_density_kgpm3;
    expect_sig_figs(std::sqrt(k / rho), row.wave_speed, row.wave_speed < 10 ? 3 : 4);
    EXPECT_DOUBLE_EQ(shear_modulus(row.phi, kSio2), 0.5 * k);
  }
  // Σ(0.35) is exactly p_m: (φmax − φmin)/(φmax − φ) − 1 = 1 there.
  EXPECT_NEAR(compressive_strength(0.35, kSio2), 260.0, 1e-10);
  expect_sig_figs(compressive_strength(0.125, kSio2), 0.629, 3);
}

TEST(SironoPorosity, CriticalFillingFactorsOfTheReferenceBranch) {
  const PorosityHistory h = branch_history(0.35, kSio2);
  expect_sig_figs(h.critical_compression, 0.3507, 4);
  expect_sig_figs(h.critical_tension, 0.3446, 4);
  // The defining equations hold to the solver's precision (relative 1e-12 of the strength).
  EXPECT_NEAR(elastic_pressure(h.critical_compression, 0.35, kSio2),
              compressive_strength(h.critical_compression, kSio2), 1e-9 * 260);
  EXPECT_NEAR(elastic_pressure(h.critical_tension, 0.35, kSio2),
              tensile_strength(h.critical_tension, kSio2), 1e-9 * 2080);
}

TEST(SironoPorosity, CompressiveStrengthContinuousAtLowerExtension) {
  const double edge = kSio2.filling_factor_min + kSio2.compressive_extension_width;
  const double at_edge = compressive_strength(edge, kSio2);
  // Continuity: a step of δ changes Σ by at most Σ'(edge⁺)·δ (+ round-off).
  const double delta = 1e-9;
  const double slope = compressive_strength_slope(edge + delta, kSio2);
  EXPECT_NEAR(compressive_strength(edge - delta, kSio2), at_edge, 1e-15 * at_edge);
  EXPECT_NEAR(compressive_strength(edge + delta, kSio2), at_edge, 2 * slope * delta + 1e-15);
  EXPECT_DOUBLE_EQ(compressive_strength(0.01, kSio2), at_edge);
  EXPECT_DOUBLE_EQ(compressive_strength_slope(0.01, kSio2), 0.0);
}

TEST(SironoPorosity, InfiniteStrengthAtAndAboveMaximumWithoutNaNDownstream) {
  for (double phi : {0.58, 0.6, 0.9}) {
    EXPECT_TRUE(std::isinf(compressive_strength(phi, kSio2)));
    EXPECT_TRUE(std::isinf(shear_strength(phi, kSio2)));
    // Downstream: the EOS stays finite (elastic on its branch) and the von Mises factor
    // min(Y²/3J2, 1) is 1, not NaN.
    const PorosityUpdate u = update_porosity(phi, branch_history(0.55, kSio2), kSio2, kDenseEnd);
    EXPECT_TRUE(std::isfinite(u.pressure));
    EXPECT_EQ(u.regime, PorosityRegime::elastic);
    const double y = shear_strength(phi, kSio2);
    EXPECT_EQ(std::min(y * y / (3 * 100.0), 1.0), 1.0);
  }
  // Close to φ_max the branch never meets Σ: φc+ is infinite, not NaN.
  const PorosityHistory h = branch_history(0.5799, kSio2);
  EXPECT_FALSE(std::isnan(h.critical_compression));
  EXPECT_GT(h.critical_compression, 0.5799);
}

// The stress update skips Y(φ) below this bound, so it must never exceed Y anywhere in the
// range: checked on a fine grid for the preset and for materials whose |T| falls with φ (b < 0)
// or whose Σ is flat (Δ = 0). For b >= 0 the bound is Y at the lower end, the same formula.
TEST(SironoPorosity, ShearStrengthLowerBoundHoldsOverTheRange) {
  MaterialParameters falling = kSio2, flat = kSio2;
  falling.tensile_strength_slope = -3.0;
  flat.compressive_power = 0.0;
  for (const MaterialParameters* m : {&kSio2, &std::as_const(falling), &std::as_const(flat)}) {
    for (double lowest : {0.05, 0.15, 0.34, 0.45, 0.579}) {
      for (double width : {0.0, 1e-4, 0.01, 0.2}) {
        const double highest = lowest + width;
        const double bound = shear_strength_lower_bound(lowest, highest, *m);
        SCOPED_TRACE(testing::Message()
                     << lowest << " " << highest << " b " << m->tensile_strength_slope);
        for (int k = 0; k <= 100; ++k) {
          EXPECT_LE(bound, shear_strength(lowest + width * k / 100.0, *m) * (1 + 1e-14));
        }
        if (m->tensile_strength_slope >= 0) {
          EXPECT_EQ(bound, shear_strength(lowest, *m));
        }
      }
    }
  }
  EXPECT_TRUE(std::isinf(shear_strength_lower_bound(0.58, 0.6, kSio2)));
}

// Drives φ along a path through update_porosity, committing the history every step, as the
// integrator does on accepted steps.
// A loading path, committed update by update. At every point the uncommitted update (the
// integrator's predicted state, reset_history = false) must give the same pressure and regime.
struct Path {
  PorosityHistory history = initial_porosity_history(0.35, kSio2);
  PorosityUpdate go(double phi) {
    const PorosityUpdate u = update_porosity(phi, history, kSio2, kDenseEnd);
    const PorosityUpdate trial = update_porosity(phi, history, kSio2, kDenseEnd, false);
    EXPECT_EQ(trial.pressure, u.pressure) << phi;
    EXPECT_EQ(trial.regime, u.regime) << phi;
    // Each update carries K(φ0′) of the branch it returns, whether it reset it or not.
    EXPECT_EQ(u.reference_bulk_modulus, bulk_modulus(u.history.reference_filling_factor, kSio2));
    EXPECT_EQ(trial.reference_bulk_modulus,
              bulk_modulus(trial.history.reference_filling_factor, kSio2));
    history = u.history;
    EXPECT_LT(history.critical_tension, history.reference_filling_factor);
    EXPECT_GT(history.critical_compression, history.reference_filling_factor);
    return u;
  }
};

TEST(SironoPorosity, LoadUnloadReloadInCompression) {
  Path path;
  EXPECT_DOUBLE_EQ(path.go(0.35).pressure, 0.0);  // a body at rest has p = 0
  // Load to 0.40 in small steps: beyond φc+ the pressure follows Σ exactly.
  for (double phi = 0.35; phi <= 0.40 + 1e-12; phi += 0.001) {
    const PorosityUpdate u = path.go(phi);
    if (phi > 0.3508) {
      EXPECT_EQ(u.regime, PorosityRegime::plastic_compaction) << phi;
      EXPECT_NEAR(u.pressure, compressive_strength(phi, kSio2), 1e-12 * u.pressure);
      // The new branch passes through (φ, Σ(φ)) to solver precision.
      EXPECT_NEAR(elastic_pressure(phi, u.history.reference_filling_factor, kSio2), u.pressure,
                  1e-9 * u.pressure);
    }
  }
  const double shifted = path.history.reference_filling_factor;
  EXPECT_GT(shifted, 0.39);  // permanent compaction: the zero-pressure point moved from 0.35 up
  EXPECT_LT(shifted, 0.40);
  // Unload: elastic on the new branch, zero pressure at the shifted φ0′, not at 0.35.
  PorosityUpdate u = path.go(0.399);
  EXPECT_EQ(u.regime, PorosityRegime::elastic);
  EXPECT_NEAR(u.pressure, elastic_pressure(0.399, shifted, kSio2), 1e-12);
  EXPECT_NEAR(path.go(shifted).pressure, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(path.history.reference_filling_factor, shifted);
  // Reload: elastic up to the old maximum, plastic again just beyond it.
  EXPECT_EQ(path.go(0.3995).regime, PorosityRegime::elastic);
  EXPECT_EQ(path.go(0.401).regime, PorosityRegime::plastic_compaction);
}

TEST(SironoPorosity, LoadUnloadReloadInTension) {
  Path path;
  for (double phi = 0.35; phi >= 0.30 - 1e-12; phi -= 0.001) {
    const PorosityUpdate u = path.go(phi);
    if (phi < 0.3445) {
      EXPECT_EQ(u.regime, PorosityRegime::plastic_expansion) << phi;
      EXPECT_NEAR(u.pressure, tensile_strength(phi, kSio2), 1e-12 * -u.pressure);
    }
  }
  const double shifted = path.history.reference_filling_factor;
  EXPECT_LT(shifted, 0.31);  // permanent expansion: φ0′ moved down
  EXPECT_GT(shifted, 0.30);
  EXPECT_EQ(path.go(0.301).regime, PorosityRegime::elastic);
  EXPECT_NEAR(path.go(shifted).pressure, 0.0, 1e-9);
  EXPECT_EQ(path.go(0.3005).regime, PorosityRegime::elastic);
  EXPECT_EQ(path.go(0.299).regime, PorosityRegime::plastic_expansion);
}

// docs/model.md §3, the dense end: φ_t is where Σ becomes stiffer than the branch through it.
TEST(SironoPorosity, CompactionEndsWhereSigmaOutgrowsTheElasticBranch) {
  const double phi_t = kDenseEnd.filling_factor;
  EXPECT_GT(phi_t, 0.55);
  EXPECT_LT(phi_t, 0.575);
  const double x = kDenseEnd.branch.reference_filling_factor;
  EXPECT_NEAR(kDenseEnd.pressure, compressive_strength(phi_t, kSio2), 1e-12 * kDenseEnd.pressure);
  EXPECT_NEAR(elastic_pressure(phi_t, x, kSio2), kDenseEnd.pressure, 1e-9 * kDenseEnd.pressure);
  // Tangency: the bisection is converged to 1e-13 in φ; Σ'' ~ 1e9 Pa there, so the slopes agree
  // to 1e-6 relative.
  EXPECT_NEAR(compressive_strength_slope(phi_t, kSio2), bulk_modulus(x, kSio2) / x,
              1e-6 * bulk_modulus(x, kSio2) / x);
  EXPECT_TRUE(std::isinf(kDenseEnd.branch.critical_compression));
  // Close to φ_max no branch passes through (φ, Σ(φ)): the reset reports it.
  EXPECT_TRUE(std::isnan(
      reference_filling_factor_through(0.579, compressive_strength(0.579, kSio2), kSio2)));
}

// docs/model.md §3: loading 0.35 → 0.75 and back, in small and large increments: p monotone in
// loading, continuous, finite, elastic unloading from above φ_max; the history as §3 says.
TEST(SironoPorosity, LoadThroughTheDenseEndAndUnloadInSmallAndLargeIncrements) {
  const double phi_t = kDenseEnd.filling_factor;
  const double densest = kDenseEnd.branch.reference_filling_factor;
  // The steepest slope on the path is the densest branch's K(φ0′)/φ0′ (Σ' < it below φ_t).
  const double max_slope = bulk_modulus(densest, kSio2) / densest;
  for (double increment : {0.0005, 0.01, 0.05, 0.2}) {
    Path path;
    double previous_phi = 0.35, previous_p = 0.0, previous_reference = 0.35;
    for (double phi = 0.35 + increment; phi <= 0.75 + 1e-12; phi += increment) {
      const PorosityUpdate u = path.go(phi);
      ASSERT_TRUE(std::isfinite(u.pressure)) << phi;
      EXPECT_GE(u.pressure, previous_p) << "increment " << increment << ", φ " << phi;
      if (increment < 0.001) {  // continuity: no jump larger than the steepest slope allows
        EXPECT_LE(u.pressure - previous_p, 1.001 * max_slope * (phi - previous_phi)) << phi;
      }
      EXPECT_GE(path.history.reference_filling_factor, previous_reference) << phi;
      if (phi > phi_t) {
        EXPECT_DOUBLE_EQ(path.history.reference_filling_factor, densest) << phi;
        EXPECT_NEAR(u.pressure, elastic_pressure(phi, densest, kSio2), 1e-9 * u.pressure);
      } else if (phi > 0.3508) {
        EXPECT_NEAR(u.pressure, compressive_strength(phi, kSio2), 1e-12 * u.pressure) << phi;
      }
      previous_phi = phi, previous_p = u.pressure;
      previous_reference = path.history.reference_filling_factor;
    }
    // At 0.75 every increment lands on the same state: the densest branch.
    EXPECT_DOUBLE_EQ(path.history.reference_filling_factor, densest) << increment;
    EXPECT_NEAR(previous_p, elastic_pressure(0.75, densest, kSio2), 1e-9 * previous_p);
    // Unload elastically, through φ_max, down to the zero-pressure point of the densest branch.
    for (double phi = 0.75 - increment; phi >= densest - 1e-12; phi -= increment) {
      const PorosityUpdate u = path.go(phi);
      EXPECT_EQ(u.regime, PorosityRegime::elastic) << phi;
      EXPECT_LE(u.pressure, previous_p) << phi;
      EXPECT_NEAR(u.pressure, elastic_pressure(phi, densest, kSio2), 1e-9 * kDenseEnd.pressure);
      previous_p = u.pressure;
    }
    EXPECT_DOUBLE_EQ(path.history.reference_filling_factor, densest);
    EXPECT_NEAR(path.go(densest).pressure, 0.0, 1e-9);
  }
}

// One large increment lands where many small ones along the same path do (below φ_t too).
TEST(SironoPorosity, OneLargeIncrementEqualsManySmallOnes) {
  Path fine, coarse;
  for (double phi = 0.351; phi <= 0.45 + 1e-12; phi += 0.001) fine.go(phi);
  const PorosityUpdate u = coarse.go(0.45);
  EXPECT_EQ(u.regime, PorosityRegime::plastic_compaction);
  EXPECT_NEAR(coarse.history.reference_filling_factor, fine.history.reference_filling_factor,
              1e-12);
  EXPECT_NEAR(u.pressure, compressive_strength(0.45, kSio2), 1e-12 * u.pressure);
}

// The stored elastic energy per unit mass is ∫ p_el dV along the branch, V = 1/(ρ_s φ): checked
// against a 2,000-interval Simpson quadrature of that integral (error ~1e-12 relative) and, for a
// small strain ε, against its leading term K ε² / (2 ρ_s φ0′) (relative error O(ε) = 1e-3).
TEST(SironoPorosity, ElasticEnergyIsThePressureWorkAlongTheBranch) {
  const double reference = 0.40;
  for (double phi : {0.399, 0.401, 0.37, 0.43}) {
    const int n = 2000;
    const double a = reference, b = phi, step = (b - a) / n;
    auto integrand = [&](double x) {  // p_el dV/dφ with dV = −dφ/(ρ_s φ²), work done on the dust
      return elastic_pressure(x, reference, kSio2) / (kSio2.matrix_density_kgpm3 * x * x);
    };
    double simpson = integrand(a) + integrand(b);
    for (int k = 1; k < n; ++k) simpson += (k % 2 ? 4 : 2) * integrand(a + k * step);
    simpson *= step / 3;
    const double energy = elastic_energy_per_mass(phi, reference, kSio2);
    EXPECT_GT(energy, 0.0) << phi;
    EXPECT_NEAR(energy, simpson, 1e-9 * energy) << phi;
  }
  const double strain = 1e-3;
  EXPECT_NEAR(elastic_energy_per_mass(reference * (1 + strain), reference, kSio2),
              bulk_modulus(reference, kSio2) * strain * strain /
                  (2 * kSio2.matrix_density_kgpm3 * reference),
              2e-3 * bulk_modulus(reference, kSio2) * strain * strain /
                  (2 * kSio2.matrix_density_kgpm3 * reference));
}

TEST(SironoPorosity, ImplicitResetDiffersFromExplicitByUnderOnePercent) {
  // docs/model.md §3: evaluating K at φ instead of φ0′ changes K by under 1 %.
  const double phi = 0.42, p = compressive_strength(phi, kSio2);
  const double implicit = reference_filling_factor_through(phi, p, kSio2);
  EXPECT_LT(std::abs(bulk_modulus(implicit, kSio2) / bulk_modulus(phi, kSio2) - 1), 0.01);
  EXPECT_NEAR(elastic_pressure(phi, implicit, kSio2), p, 1e-9 * p);
}

TEST(MaterialParameters, PresetOverridesAndValidation) {
  EXPECT_THROW(material_preset("basalt"), SpecError);
  MaterialParameters m = kSio2;
  apply_material_overrides(m, {{"bulk_modulus_rbd_pa", 5000.0}});
  EXPECT_EQ(m.bulk_modulus_rbd_pa, 5000.0);
  try {
    apply_material_overrides(m, {{"bulk_modulus_rbd_pa", -1.0}});
    FAIL() << "negative modulus accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "material.overrides.bulk_modulus_rbd_pa");
    EXPECT_NE(std::string(e.what()).find("(0, 1e+12] Pa"), std::string::npos) << e.what();
  }
  EXPECT_THROW(apply_material_overrides(m, {{"youngs_modulus", 1.0}}), SpecError);
  MaterialParameters crossed = kSio2;
  crossed.filling_factor_min = 0.579;
  try {
    validate_material(crossed);
    FAIL() << "φ_min + ε ≥ φ_max accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "material.filling_factor_max");
  }
  EXPECT_NO_THROW(validate_material(kSio2));
  EXPECT_EQ(material_to_map(kSio2).size(), material_parameter_declarations().size());
}

}  // namespace
}  // namespace fourpop
