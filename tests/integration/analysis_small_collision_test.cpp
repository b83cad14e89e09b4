// A tiny real collision through run_collision (simulate, analyse, provenance): the outcome comes
// back only when every invariant holds, so this checks the analysis on a state the SPH code made.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "fourpop/collision.hpp"
#include "fourpop/error.hpp"

namespace fourpop {
namespace {

// Head-on, 1.6 cm target on 1.2 cm projectile at Δx = 4 mm (4 and 3 spacings per radius, a few
// hundred particles), 1 m/s, 1.5 ms (some tens of steps: seconds of runtime). The bodies start
// Δx apart, inside the kernel support 2h = 2.4 Δx, so they interact from t = 0, and the default
// linking length (2h) joins them into one fragment at this coarse resolution.
constexpr double kDx = 0.004, kRt = 0.016, kRp = 0.012, kV0 = 1.0;

CollisionSpec small_spec() {
  CollisionSpec spec;
  spec.target = {kRt, 0.35, {0, 0, 0}};
  spec.projectile = {kRp, 0.35, {0, 0, 0}};
  spec.velocity_mps = kV0;
  spec.lattice_spacing_m = kDx;
  spec.end_time_s = 0.0015;
  spec.numerics.threads = 1;
  return spec;
}

TEST(AnalysisSmallCollision, OutcomeOfARealRunIsConsistent) {
  const CollisionSpec spec = small_spec();
  int progress_calls = 0;
  const Outcome o = run_collision(
      spec, [&](const SimulationProgress&) { ++progress_calls; }, std::stop_token{});

  const double m_t = o.initial.target_mass_kg, m_p = o.initial.projectile_mass_kg;
  // Masses of the lattice spheres: N φ ρ_s Δx³, N near the sphere volume over Δx³; at 3–4
  // spacings per radius the lattice count scatters by ~3/(r/Δx) ≈ 25 % around it.
  const double cell_mass = 0.35 * 2000 * std::pow(kDx, 3);
  EXPECT_NEAR(m_t, static_cast<double>(o.initial.target_particles) * cell_mass, 1e-12 * m_t);
  const double sphere_t = 4.18879 * std::pow(kRt / kDx, 3),
               sphere_p = 4.18879 * std::pow(kRp / kDx, 3);
  EXPECT_NEAR(static_cast<double>(o.initial.target_particles), sphere_t, 0.25 * sphere_t);
  EXPECT_NEAR(static_cast<double>(o.initial.projectile_particles), sphere_p, 0.25 * sphere_p);
  EXPECT_EQ(o.final_particles + o.diagnostics.removed_particles,
            o.initial.target_particles + o.initial.projectile_particles);

  // Initial energy in the centre-of-mass frame: ½ μ v0², μ = m_t m_p / (m_t + m_p); lab: ½ m_p v0².
  const double mu = m_t * m_p / (m_t + m_p);
  EXPECT_NEAR(o.energy.initial_j, 0.5 * mu * kV0 * kV0, 1e-12 * 0.5 * mu * kV0 * kV0);
  EXPECT_NEAR(o.energy.lab_initial_j, 0.5 * m_p * kV0 * kV0, 1e-12 * 0.5 * m_p * kV0 * kV0);
  // No energy source in the model (elastic energy starts at zero), so the kinetic energy can only
  // fall, up to the integrator's error: the second-order stepper at C = 0.3 keeps that far
  // below 1 % of E_0 over a few hundred steps.
  EXPECT_GT(o.energy.dissipated_j, -0.01 * o.energy.initial_j);
  EXPECT_LE(o.energy.final_j, 1.01 * o.energy.initial_j);

  // A gentle 1 m/s contact of porous bodies: nothing is torn into many pieces; the target stays
  // the largest fragment and keeps at least its mass minus a few per cent.
  EXPECT_GE(o.largest.mass_kg, 0.9 * m_t);
  EXPECT_GE(o.largest.filling_factor_mean, 0.35 * (1 - 1e-3));
  // 1.5 ms is far too short for the contact to end (docs/model.md §8): the outcome is UNRESOLVED,
  // with no Güttler type, and the reason says why and what the populations read as at the cap.
  EXPECT_FALSE(o.settled);
  EXPECT_EQ(o.stop_reason, StopReason::cap_reached);
  EXPECT_EQ(o.classification.broad, BroadClass::unresolved);
  EXPECT_EQ(o.classification.guttler, GuttlerType::unspecified);
  EXPECT_NE(o.classification.reason.find("at the cap the populations read as"), std::string::npos);
  EXPECT_LT(o.diagnostics.linear_momentum_error, 1e-10);

  // Provenance.
  EXPECT_FALSE(o.provenance.code_version.empty());
  EXPECT_TRUE(
      std::regex_match(o.provenance.created_at, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << o.provenance.created_at;
  EXPECT_EQ(o.provenance.material.at("matrix_density_kgpm3"), 2000);
  EXPECT_TRUE(o.provenance.choices.count("analysis.frame"));
  EXPECT_TRUE(o.provenance.choices.count("classification.tolerances"));
  EXPECT_TRUE(o.provenance.choices.count("kernel"));
  EXPECT_EQ(o.spec.velocity_mps, kV0);
  EXPECT_GT(progress_calls, 0);
  std::printf(
      "outcome: %s / %s; m1/m_t = %.4f, m2/m_p = %.4f, m_pw = %.3g kg, m_sr = %.3g kg, "
      "E0 = %.4g J, Ediss = %.4g J, steps %llu, wall %.2f s\n  reason: %s\n",
      broad_class_name(o.classification.broad), guttler_type_name(o.classification.guttler),
      o.largest.mass_kg / m_t, o.second.mass_kg / m_p, o.power_law.mass_kg,
      o.sub_resolution.mass_kg, o.energy.initial_j, o.energy.dissipated_j,
      static_cast<unsigned long long>(o.diagnostics.steps), o.diagnostics.wall_time_s,
      o.classification.reason.c_str());
}

TEST(AnalysisSmallCollision, RemovedParticlesAreAccounted) {
  // Removal radius just above r_t + r_p (the smallest the spec allows) about the initial centre
  // of mass, which lies ~1 cm from the target's centre towards the projectile: the back of the
  // projectile, ~3 cm from it, is removed at the first step. The mass invariant then holds only
  // if removed mass is counted.
  CollisionSpec spec = small_spec();
  spec.numerics.removal_radius_m = kRt + kRp + 1e-4;
  const Outcome o = run_collision(spec, {}, std::stop_token{});
  ASSERT_GT(o.diagnostics.removed_particles, 0u);
  const double cell_mass = 0.35 * 2000 * std::pow(kDx, 3);
  EXPECT_NEAR(o.removed_mass_kg, static_cast<double>(o.diagnostics.removed_particles) * cell_mass,
              1e-12 * o.removed_mass_kg);
  EXPECT_GT(o.energy.removed_j, 0);
  EXPECT_NE(o.classification.reason.find("removed"), std::string::npos);
  EXPECT_EQ(o.final_particles + o.diagnostics.removed_particles,
            o.initial.target_particles + o.initial.projectile_particles);
}

TEST(AnalysisSmallCollision, RefusesABadSpecAndHonoursCancellation) {
  CollisionSpec bad = small_spec();
  bad.velocity_mps = -1;
  EXPECT_THROW(run_collision(bad, {}, std::stop_token{}), SpecError);
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(run_collision(small_spec(), {}, stop.get_token()), Cancelled);
}

}  // namespace
}  // namespace fourpop
