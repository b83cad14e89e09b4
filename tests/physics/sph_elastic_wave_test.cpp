// docs/model.md §9: the elastic wave speed matches c_l = sqrt((K + 4μ/3)/ρ).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "periodic_images.hpp"

namespace fourpop {
namespace {

// A fully periodic box of dust at φ = 0.35, 40 Δx long in x and 4 Δx across, carrying a
// standing longitudinal wave v_x = A sin(kx), k = 2π/L (uniaxial strain, so the modulus is
// K + 4μ/3). The projection a(t) = Σ m v_x sin(kx₀) ∝ cos(ωt) crosses zero at T/4 and 3T/4;
// the half period gives c = L / (2 (t₂ − t₁)). A = 1 mm/s keeps the strain (6e-5) deep inside
// the elastic window (φc+ − φ0 = 7e-4) and the shear stress far below Y.
// Expected error without the artificial stress: the lattice quadrature of the kernel gradient is
// 1.8 % low at h = 1.2 Δx (kernel_normalisation_test) and scales both the strain rate and the
// stress divergence, so c comes out ~1.8 % low; SPH dispersion at 40 particles per wavelength
// (k h = 0.19) adds under 1 %; the zero crossings are interpolated within a step (dt/T ≈ 0.6 %).
// Tolerance 3.5 %. With the artificial stress on (ε = 0.25) the tensile half-cycles are softened
// at the particle scale by up to ε, which slows the wave further: tolerance 6 % (measured −4.2 %).
double wave_speed_ratio(bool tensile_correction) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const double dx = 0.001, phi = 0.35;
  const int nx = 40, ny = 4;
  const double length = nx * dx;
  std::vector<Vec3> points;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < ny; ++k)
        points.push_back({(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx});
  ParticleSet p;
  append_body(p, points, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, phi, dx, 1.2 * dx, BodyId::target, m);
  const double amplitude = 1e-3, wave_number = 2 * std::numbers::pi / length;
  for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = amplitude * std::sin(wave_number * p.x[i]);
  const std::size_t real = p.size();
  const std::vector<double> x0(p.x.begin(), p.x.end());
  const auto images = testing::add_periodic_images(p, real, {length, ny * dx, ny * dx},
                                                   {true, true, true}, 2.4 * dx * 1.01);
  StepperOptions options;
  options.resort_interval = 0;
  options.prescribed.assign(p.size(), 0);
  for (std::size_t i = real; i < p.size(); ++i) options.prescribed[i] = 1;
  options.boundary_update = [&images](ParticleSet& s) { images.refresh(s); };
  Numerics n;
  n.threads = 2;
  n.tensile_correction = tensile_correction;
  KickDriftKick stepper(p, m, n, options);

  auto projection = [&] {
    double a = 0;
    for (std::size_t i = 0; i < real; ++i) a += p.vx[i] * std::sin(wave_number * x0[i]);
    return a;
  };
  const double c = std::sqrt((bulk_modulus(phi, m) + 4.0 / 3.0 * shear_modulus(phi, m)) /
                             (phi * m.matrix_density_kgpm3));
  std::vector<double> crossings;
  double previous = projection(), previous_time = 0;
  const double end = 1.2 * length / c;
  while (stepper.time() < end && crossings.size() < 2) {
    stepper.step(end);
    const double now = projection();
    if ((previous > 0) != (now > 0))
      crossings.push_back(previous_time +
                          (stepper.time() - previous_time) * previous / (previous - now));
    previous = now, previous_time = stepper.time();
  }
  EXPECT_EQ(crossings.size(), 2u);
  if (crossings.size() != 2) return 0;
  const double measured = length / (2 * (crossings[1] - crossings[0]));
  std::printf(
      "tensile correction %s: c_l expected %.4f m/s, measured %.4f m/s (%+.3f %%), %llu "
      "steps\n",
      tensile_correction ? "on" : "off", c, measured, 100 * (measured / c - 1),
      (unsigned long long)stepper.steps());
  return measured / c;
}

TEST(ElasticWave, LongitudinalSpeedIsCl) {
  EXPECT_NEAR(wave_speed_ratio(false), 1.0, 0.035);
}

TEST(ElasticWave, LongitudinalSpeedWithArtificialStress) {
  EXPECT_NEAR(wave_speed_ratio(true), 1.0, 0.06);
}

}  // namespace
}  // namespace fourpop
