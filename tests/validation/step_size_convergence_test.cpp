// Step-size convergence of whole collisions (docs/numerics.md, "Step-size convergence"): the
// paper geometry (6 cm onto 10 cm, φ = 0.35, head-on) at Δx = 7.8 mm, a slow, a medium and a
// fast collision, each run at Courant factor 0.3 and 0.15 until it settles (or its cap). Long:
// label `validation`, skipped by scripts/test.sh; run with
//   ctest --test-dir build -L validation --output-on-failure
// (about 1.5 CPU-hours on this 2-core machine; each run uses all cores).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fourpop/collision.hpp"

namespace fourpop {
namespace {

CollisionSpec paper_geometry(double velocity, double cap, double courant) {
  CollisionSpec s;
  s.target = {0.10, 0.35, {0, 0, 0}};
  s.projectile = {0.06, 0.35, {0, 0, 0}};
  s.velocity_mps = velocity;
  s.lattice_spacing_m = 0.0078;
  s.end_time_s = cap;
  s.numerics.courant_factor = courant;
  return s;
}

void print(const char* label, const Outcome& o) {
  const SimulationDiagnostics& d = o.diagnostics;
  std::printf(
      "%s: m1 %.4f m2 %.4f m_pw %.4f m_sr %.4f kg, phi1 %.4f, dissipated %.5g of %.5g J, "
      "settled %d at %.4g s, %llu steps, mean step %.3g s (Courant %.3g s)\n",
      label, o.largest.mass_kg, o.second.mass_kg, o.power_law.mass_kg, o.sub_resolution.mass_kg,
      o.largest.filling_factor_mean, o.energy.dissipated_j, o.energy.initial_j, int(o.settled),
      o.settled_time_s, (unsigned long long)d.steps, d.mean_time_step_s,
      d.mean_courant_time_step_s);
}

// Tolerances: population masses within 1 % of the total mass (the classification's relative mass
// tolerance, so a class cannot flip within it); φ1 within 0.005 (half the 0.01 bin of the
// filling-factor histograms); dissipated energy within 1 % of the initial kinetic energy (the
// energy budget's own time-integration error is 1e-5 of it, tests/physics/
// sph_energy_channels_test.cpp). Measured at 17.5 m/s to 0.3 s: φ1 0.45700 against 0.45687,
// dissipated energy equal to 6 figures. The mean step must be at least half the mean Courant limit
// of the run's own states (docs/model.md §4: no accuracy limit beyond Courant is needed).
void expect_converged(double velocity, double cap) {
  const Outcome coarse = run_collision(paper_geometry(velocity, cap, 0.3), {}, {});
  const Outcome fine = run_collision(paper_geometry(velocity, cap, 0.15), {}, {});
  print("C = 0.3 ", coarse);
  print("C = 0.15", fine);
  const double total = coarse.initial.target_mass_kg + coarse.initial.projectile_mass_kg;
  EXPECT_NEAR(coarse.largest.mass_kg, fine.largest.mass_kg, 0.01 * total);
  EXPECT_NEAR(coarse.second.mass_kg, fine.second.mass_kg, 0.01 * total);
  EXPECT_NEAR(coarse.power_law.mass_kg, fine.power_law.mass_kg, 0.01 * total);
  EXPECT_NEAR(coarse.sub_resolution.mass_kg, fine.sub_resolution.mass_kg, 0.01 * total);
  EXPECT_NEAR(coarse.largest.filling_factor_mean, fine.largest.filling_factor_mean, 0.005);
  EXPECT_NEAR(coarse.energy.dissipated_j, fine.energy.dissipated_j, 0.01 * coarse.energy.initial_j);
  EXPECT_EQ(coarse.classification.broad, fine.classification.broad);
  for (const Outcome* o : {&coarse, &fine})
    EXPECT_GE(o->diagnostics.mean_time_step_s, 0.5 * o->diagnostics.mean_courant_time_step_s);
}

TEST(StepSizeConvergence, Slow0p2MetresPerSecond) {
  expect_converged(0.2, 0.6);
}
TEST(StepSizeConvergence, Medium5MetresPerSecond) {
  expect_converged(5.0, 0.3);
}
TEST(StepSizeConvergence, Fast17p5MetresPerSecond) {
  expect_converged(17.5, 0.3);
}

}  // namespace
}  // namespace fourpop
