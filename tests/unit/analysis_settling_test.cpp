// Settling detection (analysis/settling.hpp) on synthetic states: two lattice blocks in contact or
// apart, moving towards or away from each other, and a partition that keeps changing.
#include <gtest/gtest.h>

#include <cmath>

#include "fourpop/analysis/settling.hpp"
#include "fourpop/material/material_parameters.hpp"

namespace fourpop {
namespace {

constexpr double kDx = 0.005;

// A cube of n³ particles of 1 g, spacing kDx, lower corner at `corner`, all moving with `v`.
void add_block(ParticleSet& ps, BodyId body, int n, Vec3 corner, Vec3 v) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const std::size_t p = ps.size();
        ps.resize(p + 1);
        ps.x[p] = corner[0] + i * kDx;
        ps.y[p] = corner[1] + j * kDx;
        ps.z[p] = corner[2] + k * kDx;
        ps.vx[p] = v[0];
        ps.vy[p] = v[1];
        ps.vz[p] = v[2];
        ps.mass[p] = 1e-3;
        ps.density[p] = 700;
        ps.smoothing_length[p] = 1.2 * kDx;
        ps.body[p] = std::uint8_t(body);
        ps.id[p] = std::uint32_t(p);
      }
}

SettlingCriteria criteria() {
  SettlingCriteria c;
  c.check_interval_s = 1e-3;
  c.window_s = 5e-3;
  c.minimum_time_s = 5e-3;
  c.speed_tolerance_mps = 0.01;  // 1 % of a 1 m/s impact
  c.resolution_particles = 8;
  c.linking_length_m = 2.4 * kDx;  // 2h, h = 1.2 dx
  return c;
}

// Target block (5³) at rest; projectile block (4³) `gap` (between facing lattice planes) away along
// +x, moving with speed u along +x (u > 0: receding).
ParticleSet two_blocks(double gap, double u) {
  ParticleSet ps;
  add_block(ps, BodyId::target, 5, {0, 0, 0}, {0, 0, 0});
  // Offset by half a spacing in y and z so both centres lie on the x axis: the body-wise speed
  // along the line of centres is then u itself.
  add_block(ps, BodyId::projectile, 4, {4 * kDx + gap, 0.5 * kDx, 0.5 * kDx}, {u, 0, 0});
  return ps;
}

// Runs checks every interval for `checks` checks, with the state drawn by `state(t)`.
template <class State>
SettlingVerdict run_checks(SettlingDetector& detector, int checks, State state) {
  const SettlingCriteria& c = detector.criteria();
  for (int k = 1; k <= checks; ++k) {
    const double t = k * c.check_interval_s;
    detector.add(settling_check(state(t), t, c));
  }
  return detector.verdict();
}

TEST(SettlingCheck, MeasuresBodyWiseVelocityAcrossAContact) {
  // Lattice planes kDx apart: linked (2.4 dx), one fragment holding both bodies.
  const SettlingCheck c = settling_check(two_blocks(kDx, 0.3), 0.0, criteria());
  EXPECT_EQ(c.fragments, 1u);
  EXPECT_EQ(c.large_fragments, 1u);
  EXPECT_NEAR(c.max_receding_mps, 0.3, 1e-12);
  EXPECT_EQ(c.max_approaching_mps, 0.0);
  EXPECT_EQ(c.population_fragments[0], 1u);
  EXPECT_EQ(c.population_fragments[1], 0u);
  EXPECT_NEAR(c.population_mass_kg[0], (125 + 64) * 1e-3, 1e-12);

  const SettlingCheck approaching = settling_check(two_blocks(kDx, -0.5), 0.0, criteria());
  EXPECT_NEAR(approaching.max_approaching_mps, 0.5, 1e-12);
  EXPECT_EQ(approaching.max_receding_mps, 0.0);
}

TEST(SettlingCheck, SeparateFragmentsOnAMeetingCourseAreClosing) {
  // 10 cm apart, projectile coming back at 0.2 m/s head-on: closing.
  const SettlingCheck head_on = settling_check(two_blocks(0.1, -0.2), 0.0, criteria());
  EXPECT_EQ(head_on.fragments, 2u);
  EXPECT_EQ(head_on.max_receding_mps, 0.0);  // no fragment holds both bodies
  EXPECT_NEAR(head_on.max_closing_mps, 0.2, 1e-9);
  EXPECT_EQ(head_on.population_fragments[1], 1u);  // a second fragment

  // Same distance, moving mostly sideways: the centres pass ~10 cm apart, beyond the
  // bounding radii plus a linking length (~4 cm): no collision ahead.
  ParticleSet passing;
  add_block(passing, BodyId::target, 5, {0, 0, 0}, {0, 0, 0});
  add_block(passing, BodyId::projectile, 4, {0.1, 0, 0}, {-0.02, 0.2, 0});
  EXPECT_EQ(settling_check(passing, 0.0, criteria()).max_closing_mps, 0.0);
}

TEST(SettlingDetector, InContactAndRecedingIsNotSettled) {
  // A slow rebound at 5 % of the impact speed: the facing lattice planes start one spacing apart
  // and open by 0.05 mm per check, so the bodies stay linked (2.4 spacings) for all 10 checks,
  // twice the window.
  SettlingDetector detector(criteria());
  const SettlingVerdict v =
      run_checks(detector, 10, [](double t) { return two_blocks(kDx + 0.05 * t, 0.05); });
  EXPECT_FALSE(v.settled());
  EXPECT_EQ(v.state, SettlingState::separating);
  EXPECT_EQ(v.reason, NotSettledReason::in_contact_receding);
  EXPECT_EQ(settling_progress_text(v, detector.criteria()), "separating");
  const std::string words = not_settled_description(v, detector.history().back(), criteria());
  EXPECT_NE(words.find("still in contact but receding"), std::string::npos) << words;
}

TEST(SettlingDetector, InContactAndCompactingIsNotSettled) {
  SettlingDetector detector(criteria());
  const SettlingVerdict v = run_checks(detector, 10, [](double) { return two_blocks(kDx, -0.3); });
  EXPECT_EQ(v.state, SettlingState::contact);
  EXPECT_EQ(v.reason, NotSettledReason::in_contact_compacting);
}

TEST(SettlingDetector, SeparatedAndRecedingSettlesAfterTheWindow) {
  // Two fragments 5 cm apart flying apart at 0.3 m/s: a finished bounce. Calm (receding pairs of
  // separate fragments never meet again) and unchanged from the first check on, so settled at the
  // first check at which a full window lies behind: t = interval + window = 6 ms.
  SettlingDetector detector(criteria());
  const auto state = [](double t) { return two_blocks(0.05 + 0.3 * t, 0.3); };
  SettlingVerdict v;
  for (int k = 1; k <= 5; ++k) {
    const double t = k * 1e-3;
    v = detector.add(settling_check(state(t), t, detector.criteria()));
    EXPECT_FALSE(v.settled()) << "at check " << k;
    EXPECT_EQ(v.state, SettlingState::settling);
    EXPECT_EQ(v.reason, NotSettledReason::window_incomplete);
  }
  EXPECT_EQ(settling_progress_text(v, detector.criteria()), "settling 4/5 ms");
  v = detector.add(settling_check(state(6e-3), 6e-3, detector.criteria()));
  EXPECT_TRUE(v.settled());
  EXPECT_EQ(v.reason, NotSettledReason::none);
  EXPECT_DOUBLE_EQ(v.calm_since_s, 1e-3);
}

TEST(SettlingDetector, NothingSettlesBeforeTheMinimumTime) {
  SettlingCriteria c = criteria();
  c.minimum_time_s = 20e-3;
  SettlingDetector detector(c);
  const SettlingVerdict v =
      run_checks(detector, 10, [](double t) { return two_blocks(0.05 + 0.3 * t, 0.3); });
  EXPECT_FALSE(v.settled());  // t = 10 ms < 20 ms, although calm for 9 ms > window
  EXPECT_EQ(v.reason, NotSettledReason::window_incomplete);
}

TEST(SettlingDetector, APartitionThatKeepsChangingIsNotSettled) {
  // Calm throughout (everything at rest), but every check one more particle breaks off the
  // target block: 1/189 of the mass moves from the largest fragment to the sub-resolution
  // population per check, more than the 1 % tolerance after two checks, so the calm unchanged
  // stretch never reaches the window.
  SettlingDetector detector(criteria());
  const SettlingVerdict v = run_checks(detector, 12, [](double t) {
    ParticleSet ps = two_blocks(kDx, 0.0);
    const int broken = int(std::lround(t / 1e-3));
    for (int k = 0; k < broken; ++k) {
      ps.x[std::size_t(k)] = -1.0 - 0.1 * k;  // each 10 cm from the others
      ps.y[std::size_t(k)] = 0.5;
    }
    return ps;
  });
  EXPECT_FALSE(v.settled());
  EXPECT_EQ(v.state, SettlingState::changing);
  EXPECT_EQ(v.reason, NotSettledReason::partition_changing);
  EXPECT_EQ(detector.history().back().population_fragments[3], 12u);
}

TEST(SettlingDetector, AMotionAfterACalmStretchRestartsTheWindow) {
  SettlingDetector detector(criteria());
  const auto& c = detector.criteria();
  for (int k = 1; k <= 4; ++k) detector.add(settling_check(two_blocks(0.05, 0.0), k * 1e-3, c));
  detector.add(settling_check(two_blocks(kDx, 0.2), 5e-3, c));  // a contact, receding
  for (int k = 6; k <= 10; ++k) detector.add(settling_check(two_blocks(0.05, 0.0), k * 1e-3, c));
  EXPECT_FALSE(detector.verdict().settled());  // calm since 6 ms: 4 of 5 ms
  detector.add(settling_check(two_blocks(0.05, 0.0), 11e-3, c));
  EXPECT_TRUE(detector.verdict().settled());
}

TEST(SettlingCriteria, ScaleWithTheBodiesAndTheSpec) {
  CollisionSpec spec;
  spec.target = {0.04, 0.35, {0, 0, 0}};
  spec.projectile = {0.02, 0.35, {0, 0, 0}};
  spec.velocity_mps = 2.0;
  const MaterialParameters m = material_preset(spec.material.preset);
  const double c_l = longitudinal_sound_speed_mps(0.35, m);
  // K(0.35) = 4500 (0.35/0.15)^4 Pa, μ = K/2 (the preset's ratio), ρ = 0.35 ρ_s.
  EXPECT_GT(c_l, 5.0);
  EXPECT_LT(c_l, 50.0);
  const double crossing = sound_crossing_time_s(spec, m);
  EXPECT_DOUBLE_EQ(crossing, 0.08 / c_l);
  const SettlingCriteria c = settling_criteria(spec, m, 500, 0.01);
  EXPECT_DOUBLE_EQ(c.window_s, 10 * crossing);
  EXPECT_DOUBLE_EQ(c.check_interval_s, c.window_s / 10);
  EXPECT_DOUBLE_EQ(c.speed_tolerance_mps, 0.02);
  EXPECT_EQ(c.resolution_particles, 5u);
  // No verdict before 10 crossings, or before one window where the window is longer.
  EXPECT_DOUBLE_EQ(c.minimum_time_s, 10 * crossing);
  CollisionSpec window = spec;
  window.numerics.settling_window_crossings = 2;
  EXPECT_DOUBLE_EQ(settling_criteria(window, m, 500, 0.01).window_s, 2 * crossing);
  EXPECT_DOUBLE_EQ(settling_criteria(window, m, 500, 0.01).minimum_time_s, 10 * crossing);
  window.numerics.settling_window_crossings = 12;
  EXPECT_DOUBLE_EQ(settling_criteria(window, m, 500, 0.01).minimum_time_s, 12 * crossing);
  EXPECT_DOUBLE_EQ(default_end_time_cap_s(spec, m), 4 * 0.06 / 2.0 + 20 * crossing);
  EXPECT_DOUBLE_EQ(end_time_cap_s(spec), default_end_time_cap_s(spec, m));
  spec.end_time_s = 0.01;
  EXPECT_DOUBLE_EQ(end_time_cap_s(spec, m), 0.01);
}

}  // namespace
}  // namespace fourpop
