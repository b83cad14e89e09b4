// The kernel-gradient correction (fourpop/sph/kernel_gradient_correction.hpp, docs/model.md §4):
// L = B⁻¹ inverts the moment, falls back to I where the moment is near singular, and makes the
// velocity gradient of a linear field exact at every particle of a lattice sphere, its surface
// included, where the uncorrected sum is tens of per cent off; and its momentum term conserves
// momentum and does, as kinetic power, exactly the stress work the corrected ∇v books.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "fourpop/sph/kernel_gradient_correction.hpp"
#include "fourpop/sph/solid_body_rates.hpp"
#include "support/brute_force_neighbours.hpp"
#include "support/reference_sph_rates.hpp"

namespace fourpop {
namespace {

TEST(KernelGradientCorrection, InvertsTheMomentAndFallsBackToIdentityWhenNearlySingular) {
  const SymmetricTensor3 b{0.7, 0.9, 0.5, 0.1, -0.05, 0.08};
  const SymmetricTensor3 l = kernel_gradient_correction(b);
  const double bm[3][3] = {{b.xx, b.xy, b.xz}, {b.xy, b.yy, b.yz}, {b.xz, b.yz, b.zz}};
  const double lm[3][3] = {{l.xx, l.xy, l.xz}, {l.xy, l.yy, l.yz}, {l.xz, l.yz, l.zz}};
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) {
      double product = 0;
      for (int k = 0; k < 3; ++k) product += bm[a][k] * lm[k][c];
      EXPECT_NEAR(product, a == c ? 1.0 : 0.0, 1e-14);
    }
  // A moment of neighbours on one line (rank 1, det 0) is not inverted.
  const SymmetricTensor3 line = kernel_gradient_correction({0.144, 0, 0, 0, 0, 0});
  EXPECT_EQ(line.xx, 1.0);
  EXPECT_EQ(line.yy, 1.0);
  EXPECT_EQ(line.xy, 0.0);
}

// A 12 mm dust sphere (φ 0.35, h = 1.2 Δx) on a lattice of spacing dx, at rest.
ParticleSet lattice_dust_sphere(double dx, const MaterialParameters& m) {
  ParticleSet p;
  append_body(p, lattice_sphere(0.012, dx, {0, 0, 0}), {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0.35, dx,
              1.2 * dx, BodyId::target, m);
  return p;
}

// v = A x on a lattice sphere with jittered positions: with the correction ∇v_i = A to
// round-off at every particle (a lattice sphere's corners have det B ≈ 0.025, above the
// threshold); without it the surface particles miss the absent half of their kernel.
TEST(KernelGradientCorrection, MakesTheGradientOfALinearFieldExactAtTheSurface) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const double dx = 0.002;
  ParticleSet p = lattice_dust_sphere(dx, m);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a[3][3] = {{-30, 50, 4}, {7, -30, 11}, {-3, 9, 20}};  // 1/s
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] += 0.1 * dx * u(rng), p.y[i] += 0.1 * dx * u(rng), p.z[i] += 0.1 * dx * u(rng);
    p.vx[i] = a[0][0] * p.x[i] + a[0][1] * p.y[i] + a[0][2] * p.z[i];
    p.vy[i] = a[1][0] * p.x[i] + a[1][1] * p.y[i] + a[1][2] * p.z[i];
    p.vz[i] = a[2][0] * p.x[i] + a[2][1] * p.y[i] + a[2][2] * p.z[i];
  }
  const NeighbourList list =
      testing::brute_force_neighbours(p.x, p.y, p.z, p.smoothing_length, 2.0);
  const double trace = a[0][0] + a[1][1] + a[2][2];
  double worst_corrected = 0, worst_plain = 0;
  for (bool corrected : {false, true}) {
    SphOptions options;
    options.kernel_gradient_correction = corrected;
    SphWorkspace work;
    SphRates rates;
    solid_body_rates(p, m, list, 2.0, options, {}, 1, work, rates);
    for (std::size_t i = 0; i < p.size(); ++i) {
      // Continuity is −ρ tr ∇v: its error is the trace's.
      const double error = std::abs(rates.density_rate[i] / (-p.density[i]) - trace);
      double& worst = corrected ? worst_corrected : worst_plain;
      worst = std::max(worst, error / std::abs(trace));
    }
  }
  // Exact for a linear field at every particle (one left uncorrected would be a surface
  // particle tens of per cent off): what remains is the round-off of ~60 summed terms.
  EXPECT_LT(worst_corrected, 1e-10);
  EXPECT_GT(worst_plain, 0.2);
}

// The corrected momentum term Σ_j m_j F (σ_i/ρ_i² L_i + σ_j/ρ_j² L_j)·r_ij (pair_terms.hpp) on a
// lattice sphere of uniform ρ with a random stress and velocity field: it is antisymmetric, so
// Σ m_i a_i vanishes to round-off, and its kinetic power Σ m_i v_i·a_i is minus the stress work
// Σ V_i σ_i:∇v_i of the corrected gradient to round-off (the two differ only by ρ_i/ρ_j, here
// 1). The uncorrected momentum term against the corrected ∇v, the pairing before 2026-12-22,
// misses that work by per cents at the surface: the check can fail.
TEST(KernelGradientCorrection, TheMomentumTermConservesMomentumAndBooksTheCorrectedStressWork) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const double dx = 0.002;
  ParticleSet p = lattice_dust_sphere(dx, m);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = 0.3 * u(rng), p.vy[i] = 0.3 * u(rng), p.vz[i] = 0.3 * u(rng);
    p.pressure[i] = 2000 * u(rng);
    p.sxx[i] = 800 * u(rng), p.syy[i] = 800 * u(rng), p.sxy[i] = 500 * u(rng);
    p.sxz[i] = 500 * u(rng), p.syz[i] = 500 * u(rng);
  }
  const NeighbourList list =
      testing::brute_force_neighbours(p.x, p.y, p.z, p.smoothing_length, 2.0);
  SphOptions options;
  options.tensile_correction = false;
  auto run = [&](bool corrected, testing::ReferenceSphScratch& scratch) {
    options.kernel_gradient_correction = corrected;
    SphRates rates;
    testing::reference_solid_body_rates(p, m, list, 2.0, options, {}, scratch, rates);
    return rates;
  };
  testing::ReferenceSphScratch plain_scratch, corrected_scratch;
  const SphRates plain = run(false, plain_scratch);
  const SphRates corrected = run(true, corrected_scratch);

  // Σ m_i a_i^σ (a = stress part: the viscosity is antisymmetric on its own, and the power's
  // split gives the stress part as stress_power) against the scale Σ |m_i a_i|.
  double momentum[3] = {0, 0, 0}, scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    momentum[0] += p.mass[i] * corrected.ax[i];
    momentum[1] += p.mass[i] * corrected.ay[i];
    momentum[2] += p.mass[i] * corrected.az[i];
    scale += p.mass[i] *
             (std::abs(corrected.ax[i]) + std::abs(corrected.ay[i]) + std::abs(corrected.az[i]));
  }
  for (double c : momentum) EXPECT_LT(std::abs(c), 1e-12 * scale);

  // −Σ V_i σ_i:∇v_i of a gradient, and the kinetic power Σ m_i v_i·a_i^σ of a run.
  auto booked = [&](const testing::ReferenceSphScratch& s) {
    double work = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const SymmetricTensor3 sigma = SymmetricTensor3::stress(p.pressure[i], p.deviator(i));
      work -= p.mass[i] / p.density[i] * sigma.contract(s.velocity_gradient[i].symmetric_part());
    }
    return work;
  };
  auto power = [&](const SphRates& r) {
    double sum = 0, size = 0;
    for (double w : r.stress_power) sum += w, size += std::abs(w);
    return std::pair{sum, size};
  };
  const auto [corrected_power, corrected_size] = power(corrected);
  const auto [plain_power, plain_size] = power(plain);
  EXPECT_NEAR(corrected_power, booked(corrected_scratch), 1e-10 * corrected_size);
  EXPECT_NEAR(plain_power, booked(plain_scratch), 1e-10 * plain_size);
  EXPECT_GT(std::abs(plain_power - booked(corrected_scratch)), 1e-3 * plain_size)
      << "the uncorrected momentum term should miss the corrected gradient's work";
}

}  // namespace
}  // namespace fourpop
