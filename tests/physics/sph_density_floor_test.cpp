// docs/model.md §4, the density floor: no particle's density falls below its own kernel
// contribution m W(0, h), however far the dust around it disperses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "fourpop/sph/conserved_quantities.hpp"
#include "fourpop/sph/density_floor.hpp"

namespace fourpop {
namespace {

// A dust sphere (R = 2 cm, Δx 4 mm, 552 particles, φ 0.35) thrown apart by the radial velocity
// v = ω (r/R) (x − x_c), ω = 600/s: it fails in tension at once (docs/model.md §3) and coasts
// apart, its outer shells faster than its inner ones. The integrated continuity equation thins
// such a non-uniform cloud further than a uniform one: without the floor the lowest particle
// ends at 0.48 m W(0, h) and a tenth of the particles below 0.92 m W(0, h) by t = 20 ms (measured
// with the floor disabled); a uniform expansion (v ∝ x − x_c) went only to 0.998. With the floor
// every particle stays at or above it, exactly (it is a max()), 88 of the 552 sit at it at the
// end (measured; asserted: at least 5 %), and the run is not stopped by its density changes.
TEST(DensityFloor, ADispersingCloudOfFailedDustThinsNoFurtherThanTheFloor) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  ParticleSet p;
  const double radius = 0.02, dx = 0.004, omega = 600.0;
  append_body(p, lattice_sphere(radius, dx, kProjectileLatticeOffset), {0, 0, 0}, {0, 0, 0},
              {0, 0, 0}, 0.35, dx, 1.2 * dx, BodyId::target, m);
  const Vec3 c = centre_of_mass(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(p.x[i] - c[0], p.y[i] - c[1], p.z[i] - c[2]);
    const double rate = omega * r / radius;
    p.vx[i] = rate * (p.x[i] - c[0]);
    p.vy[i] = rate * (p.y[i] - c[1]);
    p.vz[i] = rate * (p.z[i] - c[2]);
  }
  Numerics n;
  n.threads = 1;
  KickDriftKick stepper(p, m, n);
  const double w0 = kernel_unit_self_weight(n.kernel);
  // The cubic spline's W(0, h) = 1/(π h³) (docs/model.md §4, its 3D normalisation), so the floor
  // of a particle of mass ρ0 Δx³ at h = 1.2 Δx is ρ0 / (1.728 π) = 0.1842 ρ0; to round-off.
  EXPECT_NEAR(w0, 1.0 / std::numbers::pi, 1e-15);
  EXPECT_NEAR(density_floor(0.35 * 2000.0 * dx * dx * dx, 1.2 * dx, w0) / (0.35 * 2000.0),
              1.0 / (1.728 * std::numbers::pi), 1e-12);
  const double end = 0.02;
  double lowest_ratio = 1e300;  // min over steps and particles of ρ / (m W(0, h))
  while (stepper.time() < end) {
    stepper.step(end - stepper.time());
    for (std::size_t i = 0; i < p.size(); ++i)
      lowest_ratio = std::min(lowest_ratio,
                              p.density[i] / density_floor(p.mass[i], p.smoothing_length[i], w0));
  }
  std::size_t at_floor = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    at_floor += p.density[i] == density_floor(p.mass[i], p.smoothing_length[i], w0);
  std::printf("%zu particles, %llu steps, %zu at the floor, lowest ρ/ρ_min %.6f\n", p.size(),
              (unsigned long long)stepper.steps(), at_floor, lowest_ratio);
  EXPECT_GE(lowest_ratio, 1.0);
  EXPECT_GE(at_floor, p.size() / 20);
  EXPECT_NEAR(stepper.time(), end, 1e-12);
}

}  // namespace
}  // namespace fourpop
