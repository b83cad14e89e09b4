// docs/model.md §9: a 1D compaction (piston) front obeys the jump conditions with p = Σ(φ):
//   ρ1 (u_s − u_p) = ρ0 u_s   and   Σ(φ1) = ρ0 u_s u_p.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "periodic_images.hpp"

namespace fourpop {
namespace {

// A column of dust at φ0 = 0.35 along x, periodic in y and z (4 Δx), driven from x = 0 by a
// piston of three prescribed layers moving at u_p = 1 m/s; the far end is free and far enough
// (30 cm) that the elastic precursor's reflection never reaches the front. The piston layers
// mirror the density and pressure of the column layers in front of them (a mirror wall). Shear
// is switched off (μ/K = 0, a material override through the same code path) so that the axial
// stress is the pressure, as the jump conditions assume.
//
// Measured: the compacted plateau φ1 (mean φ of the layers between the piston and the front)
// and the front speed u_s (the φ = (φ0 + φ1)/2 crossing tracked between 6 and 16 ms).
//
// The elastic precursor runs ahead at c ≈ 13.8 m/s and leaves the material in front of the
// compaction front at the yield point of its branch: p_e = Σ(φc+), ρ_e = φc+ ρ_s, moving at
// u_e ≈ p_e/(ρ0 c). Across the compaction front itself the jump conditions are then
//   ρ1 (u_s − u_p) = ρ_e (u_s − u_e),   Σ(φ1) − p_e = ρ_e (u_s − u_e)(u_p − u_e),
// asserted to 3 % (front width ~3 h against 32 mm of travel; plateau still settling by ~1 %).
// docs/model.md's two-state form (p_e, u_e → 0) differs from these by p_e/Σ(φ1) ≈ 11 % in momentum
// and by u_e/u_p ≈ 3 % in mass at u_p = 1 m/s; it is asserted with those margins (15 %, 5 %).
TEST(PistonCompaction, FrontObeysJumpConditions) {
  MaterialParameters m = material_preset(kDefaultMaterialPreset);
  apply_material_overrides(m, {{"shear_to_bulk_ratio", 0.0}});
  const double dx = 0.002, phi0 = 0.35, rho0 = phi0 * m.matrix_density_kgpm3, piston_speed = 1.0;
  const int nx = 150, ny = 4, layers = 3;
  std::vector<Vec3> column, piston;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < ny; ++k)
        column.push_back({(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx});
  for (int l = 0; l < layers; ++l)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < ny; ++k)
        piston.push_back({-(l + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx});
  ParticleSet p;
  append_body(p, column, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, phi0, dx, 1.2 * dx, BodyId::target, m);
  const std::size_t column_end = p.size();
  append_body(p, piston, {0, 0, 0}, {piston_speed, 0, 0}, {0, 0, 0}, phi0, dx, 1.2 * dx,
              BodyId::projectile, m);
  const std::size_t real = p.size();
  // Piston particle (l, j, k) mirrors column particle (i = l, j, k): same index within a layer.
  const std::size_t per_layer = std::size_t(ny * ny);
  const auto images = testing::add_periodic_images(p, real, {1.0, ny * dx, ny * dx},
                                                   {false, true, true}, 2.4 * dx * 1.01);
  StepperOptions options;
  options.resort_interval = 0;
  options.prescribed.assign(p.size(), 1);
  for (std::size_t i = 0; i < column_end; ++i) options.prescribed[i] = 0;
  options.boundary_update = [&](ParticleSet& s) {
    for (std::size_t k = 0; k < real - column_end; ++k) {
      const std::size_t i = column_end + k, mirror = k;  // layer l ↔ column layer l
      s.density[i] = s.density[mirror];
      s.pressure[i] = s.pressure[mirror];
    }
    images.refresh(s);
  };
  Numerics n;
  n.threads = 2;
  KickDriftKick stepper(p, m, n, options);

  // Per column layer: mean x and φ.
  auto front = [&](double& plateau) {
    std::vector<double> x(nx, 0), phi(nx, 0);
    for (std::size_t i = 0; i < column_end; ++i) {
      x[i / per_layer] += p.x[i] / double(per_layer);
      phi[i / per_layer] += p.density[i] / m.matrix_density_kgpm3 / double(per_layer);
    }
    const double peak = *std::max_element(phi.begin(), phi.end());
    double sum = 0;
    int count = 0;
    for (int i = 2; i < nx; ++i)
      if (phi[i] > phi0 + 0.9 * (peak - phi0)) sum += phi[i], ++count;
    plateau = sum / count;
    const double mid = 0.5 * (phi0 + plateau);
    for (int i = 1; i < nx; ++i)
      if (phi[i - 1] >= mid && phi[i] < mid)
        return x[i - 1] + (x[i] - x[i - 1]) * (phi[i - 1] - mid) / (phi[i - 1] - phi[i]);
    return -1.0;
  };
  auto run_to = [&](double t) {
    while (stepper.time() < t * (1 - 1e-12)) stepper.step(t - stepper.time());
  };
  double plateau1 = 0, plateau2 = 0;
  run_to(6e-3);
  const double x1 = front(plateau1);
  run_to(16e-3);
  const double x2 = front(plateau2);
  const double shock_speed = (x2 - x1) / 10e-3;
  const double phi1 = plateau2;
  const double rho1 = phi1 * m.matrix_density_kgpm3;
  std::printf(
      "u_s = %.4f m/s, φ1 = %.4f (at 6 ms %.4f), Σ(φ1) = %.1f Pa, ρ0 u_s u_p = %.1f Pa, "
      "ρ1(u_s − u_p) = %.2f, ρ0 u_s = %.2f, %llu steps\n",
      shock_speed, phi1, plateau1, compressive_strength(phi1, m), rho0 * shock_speed * piston_speed,
      rho1 * (shock_speed - piston_speed), rho0 * shock_speed, (unsigned long long)stepper.steps());
  ASSERT_GT(x1, 0.0);
  ASSERT_GT(x2, x1);
  // Precursor state from the EOS: the branch of φ0 yields at φc+.
  const double phi_e = branch_history(phi0, m).critical_compression;
  const double p_e = compressive_strength(phi_e, m), rho_e = phi_e * m.matrix_density_kgpm3;
  const double c_e = std::sqrt(bulk_modulus(phi0, m) / rho0);
  const double u_e = p_e / (rho0 * c_e);
  std::printf("precursor: φ_e = %.4f, p_e = %.1f Pa, u_e = %.4f m/s\n", phi_e, p_e, u_e);
  // Across the compaction front, with the precursor state ahead of it.
  EXPECT_NEAR(rho1 * (shock_speed - piston_speed) / (rho_e * (shock_speed - u_e)), 1.0, 0.03);
  EXPECT_NEAR(
      (compressive_strength(phi1, m) - p_e) / (rho_e * (shock_speed - u_e) * (piston_speed - u_e)),
      1.0, 0.03);
  // docs/model.md §9's two-state form: ρ1 (u_s − u_p) = ρ0 u_s and Σ(φ1) = ρ0 u_s u_p.
  EXPECT_NEAR(rho1 * (shock_speed - piston_speed) / (rho0 * shock_speed), 1.0, 0.05);
  EXPECT_NEAR(compressive_strength(phi1, m) / (rho0 * shock_speed * piston_speed), 1.0, 0.15);
  // The plateau is steady.
  EXPECT_NEAR(plateau1, plateau2, 0.01);
}

}  // namespace
}  // namespace fourpop
