// One synthetic final state per row of the paper's Table 3 (seed §4.3; docs/model.md §9, last
// item), run through the whole analysis: fragment finder, populations, classifier. Target 1000 and
// projectile 300 particles of equal mass, so m_t = 1000 m, m_p = 300 m, and the default
// tolerances read: masses equal within 1 % (10 particles of m_t), debris absent below
// 1e-3 (m_t + m_p) = 1.3 particles and at most 10 ejected particles.
#include <gtest/gtest.h>

#include "analysis_synthetic.hpp"
#include "fourpop/analysis/collision_analysis.hpp"
#include "fourpop/analysis/guttler_classes.hpp"

namespace fourpop {
namespace {

using testing::SyntheticCollision;

constexpr std::uint32_t kTarget = 1000, kProjectile = 300;
constexpr double kPhiT = 0.35, kPhiP = 0.35;

SyntheticCollision bodies() {
  return SyntheticCollision(kTarget, kPhiT, kProjectile, kPhiP);
}

Outcome analyse(const SyntheticCollision& c) {
  AnalysisOptions options;
  options.linking_length_m = c.linking_length();
  return analyse_collision(c.result(), options);
}

// Masses in units of one particle's mass (all particles weigh the same here).
double in_particles(double mass_kg, const SyntheticCollision& c) {
  return mass_kg / c.particle_mass(BodyId::target);
}

TEST(GuttlerClasses, HitAndStickS1S3) {
  auto c = bodies();
  // One body; a single ejected particle (7.7e-4 of the mass, 1 particle) is below both debris
  // tolerances, so sticking stays pure.
  c.fragment(kTarget - 1, kProjectile, 0.40, {0.1, 0, 0}).singles(1, 0, 0.35, {0.5, 0, 0});
  const Outcome o = analyse(c);
  EXPECT_NEAR(in_particles(o.largest.mass_kg, c), 1299, 1e-9);
  EXPECT_EQ(o.second.mass_kg, 0);
  EXPECT_EQ(o.power_law.mass_kg, 0);
  EXPECT_EQ(o.sub_resolution.particles, 1u);
  EXPECT_EQ(o.classification.broad, BroadClass::sticking);
  EXPECT_EQ(o.classification.guttler, GuttlerType::s1_s3) << o.classification.reason;
  EXPECT_FALSE(o.classification.transition);
}

TEST(GuttlerClasses, MassTransferS4) {
  auto c = bodies();
  // m1 = m_t + 200 m_p/300 (gained 0.67 m_p > accretion_fraction 0.5), m2 = 50 < m_p.
  c.fragment(kTarget, 200, 0.40).fragment(0, 50, 0.38);
  for (const std::uint32_t n : {10u, 8u, 6u, 4u, 3u, 2u}) c.fragment(0, n, 0.37);
  c.singles(0, 17, 0.36);
  const Outcome o = analyse(c);
  EXPECT_NEAR(in_particles(o.largest.mass_kg, c), 1200, 1e-9);
  EXPECT_NEAR(in_particles(o.second.mass_kg, c), 50, 1e-9);
  EXPECT_NEAR(in_particles(o.power_law.mass_kg, c), 33, 1e-9);
  EXPECT_EQ(o.power_law.fragments, 6u);
  EXPECT_EQ(o.sub_resolution.particles, 17u);
  EXPECT_NEAR(in_particles(o.mass_transfer.projectile_mass_in_largest_kg, c), 200, 1e-9);
  EXPECT_EQ(o.mass_transfer.target_mass_in_second_kg, 0);
  EXPECT_EQ(o.classification.broad, BroadClass::sticking);
  EXPECT_EQ(o.classification.guttler, GuttlerType::s4) << o.classification.reason;
  // The worked example of docs/analysis.md §9: 5 points in the upper decade, κ = Σxy/Σx²
  // evaluated by hand to 2.2862 (r² 0.9261).
  EXPECT_TRUE(o.power_law_fit.valid);
  EXPECT_EQ(o.power_law_fit.fit_points, 5u);
  EXPECT_NEAR(o.power_law_fit.mu_pw, 10.0 / 33, 1e-14);
  EXPECT_NEAR(o.power_law_fit.kappa, 2.28623, 1e-5);
  EXPECT_NEAR(o.power_law_fit.r_squared, 0.92614, 1e-5);
}

TEST(GuttlerClasses, BouncingWithCompactionB1) {
  auto c = bodies();
  c.fragment(kTarget, 0, 0.40, {-0.1, 0, 0}).fragment(0, kProjectile, 0.42, {-0.3, 0, 0});
  const Outcome o = analyse(c);
  EXPECT_NEAR(in_particles(o.largest.mass_kg, c), 1000, 1e-9);
  EXPECT_NEAR(in_particles(o.second.mass_kg, c), 300, 1e-9);
  EXPECT_NEAR(o.largest.filling_factor_mean, 0.40, 1e-12);
  EXPECT_NEAR(o.second.filling_factor_mean, 0.42, 1e-12);
  EXPECT_EQ(o.classification.broad, BroadClass::bouncing);
  EXPECT_EQ(o.classification.guttler, GuttlerType::b1) << o.classification.reason;
}

TEST(GuttlerClasses, BouncingWithMassTransferB2) {
  auto c = bodies();
  // 50 target particles (5 % of m_t, beyond the 1 % mass tolerance) end up on the projectile.
  c.fragment(kTarget - 50, 0, 0.40, {-0.1, 0, 0}).fragment(50, kProjectile, 0.42, {-0.3, 0, 0});
  const Outcome o = analyse(c);
  EXPECT_NEAR(in_particles(o.largest.mass_kg, c), 950, 1e-9);
  EXPECT_NEAR(in_particles(o.second.mass_kg, c), 350, 1e-9);
  EXPECT_NEAR(in_particles(o.mass_transfer.target_mass_in_second_kg, c), 50, 1e-9);
  EXPECT_EQ(o.classification.broad, BroadClass::bouncing);
  EXPECT_EQ(o.classification.guttler, GuttlerType::b2) << o.classification.reason;
}

// Seed §4.2: the projectile sticks but a chip of it flies off (10 particles, 0.8 % of the total
// mass, a body by the debris tolerance): the target grew, so this is growth with one remaining
// fragment, S4, not a bounce. Seen in the 17.5 m/s paper collision at Δx = 5.2 mm
// (docs/physics.md).
TEST(GuttlerClasses, AGrownTargetWithOneChipLeftIsMassTransferNotBouncing) {
  auto c = bodies();
  c.fragment(kTarget, kProjectile - 10, 0.45, {0.01, 0, 0}).fragment(0, 10, 0.50, {-0.5, 0, 0});
  const Outcome o = analyse(c);
  EXPECT_NEAR(in_particles(o.largest.mass_kg, c), 1290, 1e-9);
  EXPECT_NEAR(in_particles(o.second.mass_kg, c), 10, 1e-9);
  EXPECT_EQ(o.classification.broad, BroadClass::sticking);
  EXPECT_EQ(o.classification.guttler, GuttlerType::s4) << o.classification.reason;
}

TEST(GuttlerClasses, FragmentationF1) {
  auto c = bodies();
  // The target breaks: m1 = 0.6 m_t, with a power-law population, singles and removed particles.
  c.fragment(600, 0, 0.42).fragment(250, 0, 0.41);
  c.fragment(0, 120, 0.39).fragment(40, 80, 0.39).fragment(30, 20, 0.38).fragment(20, 0, 0.38);
  c.fragment(10, 10, 0.37).fragment(8, 0, 0.37).fragment(5, 0, 0.37).fragment(2, 2, 0.36);
  c.singles(30, 65, 0.36).removed(5, 3, 0.35, {3, 0, 0});
  const Outcome o = analyse(c);
  EXPECT_NEAR(in_particles(o.largest.mass_kg, c), 600, 1e-9);
  EXPECT_NEAR(in_particles(o.second.mass_kg, c), 250, 1e-9);
  EXPECT_EQ(o.power_law.fragments, 8u);
  EXPECT_NEAR(in_particles(o.power_law.mass_kg, c), 347, 1e-9);
  EXPECT_EQ(o.sub_resolution.particles, 95u);
  EXPECT_NEAR(in_particles(o.removed_mass_kg, c), 8, 1e-9);
  EXPECT_EQ(o.classification.broad, BroadClass::fragmentation);
  EXPECT_EQ(o.classification.guttler, GuttlerType::f1) << o.classification.reason;
}

TEST(GuttlerClasses, ErosionF2) {
  auto c = bodies();
  // The target loses 5 % (m1 = 0.95 m_t >= (1 − 0.1) m_t): erosion.
  c.fragment(950, 0, 0.40).fragment(0, 100, 0.39);
  c.fragment(20, 60, 0.38).fragment(10, 40, 0.38).fragment(0, 30, 0.37).fragment(5, 5, 0.37);
  c.singles(15, 65, 0.36);
  const Outcome o = analyse(c);
  EXPECT_NEAR(in_particles(o.largest.mass_kg, c), 950, 1e-9);
  EXPECT_NEAR(in_particles(o.second.mass_kg, c), 100, 1e-9);
  EXPECT_EQ(o.classification.broad, BroadClass::fragmentation);
  EXPECT_EQ(o.classification.guttler, GuttlerType::f2) << o.classification.reason;
}

TEST(GuttlerClasses, FragmentationWithMassTransferF3) {
  auto c = bodies();
  // m1 = m_t + 60 (gain 0.2 m_p < 0.5), the projectile shattered into a second fragment, a
  // power-law population and singles.
  c.fragment(kTarget, 60, 0.41).fragment(0, 100, 0.39);
  for (const std::uint32_t n : {30u, 20u, 15u, 10u, 8u, 6u, 5u, 4u, 3u, 2u}) c.fragment(0, n, 0.37);
  c.singles(0, 37, 0.36);
  const Outcome o = analyse(c);
  EXPECT_NEAR(in_particles(o.largest.mass_kg, c), 1060, 1e-9);
  EXPECT_EQ(o.power_law.fragments, 10u);
  EXPECT_EQ(o.sub_resolution.particles, 37u);
  EXPECT_TRUE(o.power_law_fit.fragment_masses_kg.size() == 10u);
  EXPECT_EQ(o.classification.broad, BroadClass::sticking);
  EXPECT_EQ(o.classification.guttler, GuttlerType::f3) << o.classification.reason;
}

TEST(GuttlerClasses, StickingFragmentationTransition) {
  auto c = bodies();
  // m1 = 1005 m: within 1 % of m_t with debris present, the boundary m1 > m_t -> m1 < m_t.
  c.fragment(980, 25, 0.40).fragment(0, 200, 0.39).fragment(10, 40, 0.38).fragment(0, 20, 0.38);
  c.singles(10, 15, 0.36);
  const Outcome o = analyse(c);
  EXPECT_NEAR(in_particles(o.largest.mass_kg, c), 1005, 1e-9);
  EXPECT_EQ(o.classification.guttler, GuttlerType::sticking_fragmentation_transition)
      << o.classification.reason;
  EXPECT_TRUE(o.classification.transition);
  EXPECT_EQ(o.classification.broad, BroadClass::sticking);  // m1 >= m_t: still the growing side
}

TEST(GuttlerClasses, BouncingFragmentationTransition) {
  auto c = bodies();
  // Two bodies remain (m1 = 0.998 m_t) and 5 single particles appear: 3.8e-3 of the mass, above
  // the debris tolerance 1e-3 but within the 1 % mass tolerance.
  c.fragment(998, 0, 0.40).fragment(0, 297, 0.41).singles(2, 3, 0.36);
  const Outcome o = analyse(c);
  EXPECT_EQ(o.power_law.mass_kg, 0);
  EXPECT_EQ(o.sub_resolution.particles, 5u);
  EXPECT_EQ(o.classification.guttler, GuttlerType::bouncing_fragmentation_transition)
      << o.classification.reason;
  EXPECT_TRUE(o.classification.transition);
  EXPECT_EQ(o.classification.broad, BroadClass::fragmentation);
}

// Table 3 assumes m_t >= m_p: a heavier projectile is renamed the target.
TEST(GuttlerClasses, HeavierProjectileIsRenamedTarget) {
  SyntheticCollision c(300, 0.35, 1000, 0.35);
  c.fragment(0, 1000, 0.40).fragment(300, 0, 0.42);
  const Outcome o = analyse(c);
  EXPECT_EQ(o.classification.guttler, GuttlerType::b1) << o.classification.reason;
  EXPECT_NE(o.classification.reason.find("swapped"), std::string::npos);
}

// The classifier alone, on the boundary of the mass tolerance: 1 % of m_t decides B1 vs B2.
TEST(GuttlerClasses, MassToleranceDecidesB1VersusB2) {
  ClassificationInput in;
  in.target_mass_kg = 1.0;
  in.projectile_mass_kg = 0.5;
  in.largest.mass_kg = 1.0 - 0.009;
  in.largest.particles = 100;
  in.second.mass_kg = 0.5 + 0.009;
  in.second.particles = 50;
  EXPECT_EQ(classify_outcome(in).guttler, GuttlerType::b2);  // m2 off by 1.8 % of m_p
  in.second.mass_kg = 0.5 + 0.004;
  in.largest.mass_kg = 1.0 - 0.004;
  const Classification c = classify_outcome(in);
  EXPECT_EQ(c.guttler, GuttlerType::b1);
  EXPECT_EQ(c.mass_tolerance, 0.01);
  EXPECT_EQ(c.max_ejected_particles, 10u);
  EXPECT_EQ(c.debris_mass_tolerance, 1e-3);
  EXPECT_EQ(c.erosion_mass_fraction, 0.1);
  EXPECT_EQ(c.accretion_fraction, 0.5);
}

// Pure sticking tolerates a few ejected particles, but not more than max_ejected_particles.
TEST(GuttlerClasses, EjectedParticleCountEndsPureSticking) {
  ClassificationInput in;
  in.target_mass_kg = 1.0;
  in.projectile_mass_kg = 0.5;
  in.largest.mass_kg = 1.5 - 10 * 1e-5;
  in.largest.particles = 100000;
  in.sub_resolution.mass_kg = 10 * 1e-5;
  in.sub_resolution.particles = in.sub_resolution.fragments = 10;
  EXPECT_EQ(classify_outcome(in).guttler, GuttlerType::s1_s3);
  in.largest.mass_kg = 1.5 - 11 * 1e-5;
  in.sub_resolution.mass_kg = 11 * 1e-5;
  in.sub_resolution.particles = in.sub_resolution.fragments = 11;
  EXPECT_EQ(classify_outcome(in).guttler, GuttlerType::s4);
}

TEST(GuttlerClasses, RejectsInconsistentTolerances) {
  ClassificationTolerances t;
  t.debris_mass_tolerance = 0.02;  // above mass_tolerance: the transition band would be empty
  EXPECT_THROW(validate_tolerances(t), std::invalid_argument);
  t = {};
  t.mass_tolerance = 0;
  EXPECT_THROW(validate_tolerances(t), std::invalid_argument);
}

}  // namespace
}  // namespace fourpop
