// MODEL.md §9: a 1D compaction (piston) front obeys the jump conditions with p = Σ(φ):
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
// Tolerance 5 %: the elastic precursor runs ahead at c = sqrt(K/ρ) ≈ 13.8 m/s and moves the
// material in front of the compaction front at p/(ρ0 c) ≈ 0.03 u_p (p ≈ Σ(φ0) = 260 Pa), which
// the two-state jump conditions neglect; the front is ~3 h wide against a 32 mm travel.
TEST(PistonCompaction, FrontObeysJumpConditions) {
  MaterialParameters m = material_preset(kDefaultMaterialPreset);
  apply_material_overrides(m, {{"shear_to_bulk_ratio", 0.0}});
  const double dx = 0.002, phi0 = 0.35, rho0 = phi0 * m.matrix_density_kgpm3, piston_speed = 1.0;
  const int nx = 150, ny = 4, layers = 3;
  std::vector<Vec3> column, piston;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < ny; ++k) column.push_back({(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx});
  for (int l = 0; l < layers; ++l)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < ny; ++k) piston.push_back({-(l + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx});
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
  std::printf("u_s = %.4f m/s, φ1 = %.4f (at 6 ms %.4f), Σ(φ1) = %.1f Pa, ρ0 u_s u_p = %.1f Pa, "
              "ρ1(u_s − u_p) = %.2f, ρ0 u_s = %.2f, %llu steps\n",
              shock_speed, phi1, plateau1, compressive_strength(phi1, m),
              rho0 * shock_speed * piston_speed, rho1 * (shock_speed - piston_speed),
              rho0 * shock_speed, (unsigned long long)stepper.steps());
  ASSERT_GT(x1, 0.0);
  ASSERT_GT(x2, x1);
  // Mass: ρ1 (u_s − u_p) = ρ0 u_s.
  EXPECT_NEAR(rho1 * (shock_speed - piston_speed) / (rho0 * shock_speed), 1.0, 0.05);
  // Momentum: Σ(φ1) = ρ0 u_s u_p.
  EXPECT_NEAR(compressive_strength(phi1, m) / (rho0 * shock_speed * piston_speed), 1.0, 0.05);
  // The plateau is steady.
  EXPECT_NEAR(plateau1, plateau2, 0.01);
}

}  // namespace
}  // namespace fourpop
