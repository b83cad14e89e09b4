// Fragment kinematics and the four populations (docs/model.md §6) and the energy budget
// (docs/model.md §7) on particle sets whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "analysis_synthetic.hpp"
#include "fourpop/analysis/collision_analysis.hpp"
#include "fourpop/analysis/energy_budget.hpp"
#include "fourpop/analysis/four_populations.hpp"
#include "fourpop/analysis/friends_of_friends.hpp"

namespace fourpop {
namespace {

constexpr double kRhoS = 2000;

void add_particle(ParticleSet& ps, Vec3 r, Vec3 v, double mass, double phi,
                  BodyId body = BodyId::target) {
  const std::size_t i = ps.size();
  ps.resize(i + 1);
  ps.x[i] = r[0];
  ps.y[i] = r[1];
  ps.z[i] = r[2];
  ps.vx[i] = v[0];
  ps.vy[i] = v[1];
  ps.vz[i] = v[2];
  ps.mass[i] = mass;
  ps.density[i] = phi * kRhoS;
  ps.smoothing_length[i] = 0.012;
  ps.body[i] = static_cast<std::uint8_t>(body);
  ps.id[i] = static_cast<std::uint32_t>(i);
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

std::vector<std::uint32_t> all(const ParticleSet& ps) {
  std::vector<std::uint32_t> members(ps.size());
  std::iota(members.begin(), members.end(), 0u);
  return members;
}

// A rigid body translating with V and spinning with ω about its centre of mass has all its
// kinetic energy in translation (½ M V²) and rotation (Σ ½ m |ω × r|²), none in vibration.
void expect_rigid_motion_decomposes(const std::vector<Vec3>& lattice, const Vec3& omega) {
  const Vec3 velocity{1.5, -0.5, 0.25};
  ParticleSet ps;
  // Unequal masses, so the centre of mass is not the lattice centroid.
  for (std::size_t k = 0; k < lattice.size(); ++k) {
    add_particle(ps, lattice[k], {0, 0, 0}, 1e-3 * (1 + 0.5 * std::sin(k)), 0.35);
  }
  double mass = 0;
  Vec3 com{0, 0, 0};
  for (std::size_t i = 0; i < ps.size(); ++i) {
    mass += ps.mass[i];
    com = {com[0] + ps.mass[i] * ps.x[i], com[1] + ps.mass[i] * ps.y[i],
           com[2] + ps.mass[i] * ps.z[i]};
  }
  com = {com[0] / mass, com[1] / mass, com[2] / mass};
  double spin_energy = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Vec3 u = cross(omega, {ps.x[i] - com[0], ps.y[i] - com[1], ps.z[i] - com[2]});
    ps.vx[i] = velocity[0] + u[0];
    ps.vy[i] = velocity[1] + u[1];
    ps.vz[i] = velocity[2] + u[2];
    spin_energy += 0.5 * ps.mass[i] * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  }
  const FragmentProperties f = fragment_properties(ps, all(ps), {0, 0, 0}, kRhoS);
  const double v2 =
      velocity[0] * velocity[0] + velocity[1] * velocity[1] + velocity[2] * velocity[2];
  // Round-off: the rotational energy goes through an eigen-decomposition of I and a sum over
  // ~10³ particles, each good to ~1e-16 relative; 1e-12 leaves three orders of margin while a
  // real error (a wrong inertia term, a frame slip) is O(1).
  EXPECT_NEAR(f.translational_energy_j, 0.5 * mass * v2, 1e-12 * 0.5 * mass * v2);
  EXPECT_NEAR(f.rotational_energy_j, spin_energy, 1e-12 * spin_energy);
  EXPECT_NEAR(f.vibrational_energy_j, 0, 1e-12 * spin_energy);
  EXPECT_FALSE(f.inertia_singular);
  EXPECT_NEAR(f.velocity_mps[0], velocity[0], 1e-14);
  EXPECT_NEAR(f.centre_of_mass_m[2], com[2], 1e-15);
}

TEST(FragmentEnergies, RigidlySpinningTranslatingSphereHasNoVibration) {
  std::vector<Vec3> sphere;
  const double dx = 0.0026;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j)
      for (int k = -6; k <= 6; ++k)
        if (i * i + j * j + k * k <= 36) sphere.push_back({0.3 + i * dx, j * dx, k * dx});
  expect_rigid_motion_decomposes(sphere, {0, 0, 20.0});
  expect_rigid_motion_decomposes(sphere, {3.0, -7.0, 11.0});
}

TEST(FragmentEnergies, RigidlySpinningElongatedBlockHasNoVibration) {
  // An anisotropic inertia tensor and ω off every principal axis: L is not parallel to ω, which
  // a scalar-moment shortcut would get wrong.
  std::vector<Vec3> block;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 2; ++k) block.push_back({i * 0.01, j * 0.01, 5 + k * 0.01});
  expect_rigid_motion_decomposes(block, {1.0, 2.0, -4.0});
}

TEST(FragmentEnergies, TwoParticlesUsePseudoInverse) {
  // Two masses m at ±d on x: spinning about z at ω and separating at ±u along x. Rotation takes
  // m ω² d², vibration m u²; the inertia tensor is singular about x, and any velocity along x
  // would be pure vibration: none of it may leak into rotation through round-off.
  const double m = 2e-3, d = 0.004, omega = 30, u = 0.2;
  ParticleSet ps;
  add_particle(ps, {-d, 0, 0}, {-u, -omega * d, 0}, m, 0.4);
  add_particle(ps, {d, 0, 0}, {u, omega * d, 0}, m, 0.4);
  const FragmentProperties f = fragment_properties(ps, all(ps), {0, 0, 0}, kRhoS);
  EXPECT_TRUE(f.inertia_singular);
  EXPECT_NEAR(f.rotational_energy_j, m * omega * omega * d * d, 1e-14 * m * omega * omega * d * d);
  EXPECT_NEAR(f.vibrational_energy_j, m * u * u, 1e-14 * m * u * u);
  EXPECT_NEAR(f.translational_energy_j, 0, 1e-30);
}

TEST(FragmentEnergies, SingleParticleIsTranslationOnly) {
  ParticleSet ps;
  add_particle(ps, {1, 2, 3}, {3, 0, 4}, 0.5, 0.3);
  const FragmentProperties f = fragment_properties(ps, all(ps), {1, 0, 0}, kRhoS);
  EXPECT_DOUBLE_EQ(f.translational_energy_j, 0.5 * 0.5 * (4 + 16));  // frame moves at (1,0,0)
  EXPECT_EQ(f.rotational_energy_j, 0);
  EXPECT_EQ(f.vibrational_energy_j, 0);
  EXPECT_DOUBLE_EQ(f.filling_factor_mean, 0.3);
}

// A 4-particle fragment, a 3-particle fragment, two 2-particle fragments of equal mass, and
// single particles of which one outweighs the 2-particle fragments.
ParticleSet mixed_set() {
  ParticleSet ps;
  const double l = 0.01;  // neighbour spacing inside a fragment (linking length 0.024)
  for (int k = 0; k < 4; ++k) add_particle(ps, {k * l, 0, 0}, {1, 0, 0}, 1.0, 0.40, BodyId::target);
  for (int k = 0; k < 3; ++k) {
    add_particle(ps, {1 + k * l, 0, 0}, {0, 1, 0}, 1.0, 0.36,
                 k == 0 ? BodyId::target : BodyId::projectile);
  }
  add_particle(ps, {2, 0, 0}, {0, 0, 0}, 0.5, 0.353, BodyId::projectile);
  add_particle(ps, {2 + l, 0, 0}, {0, 0, 0}, 0.5, 0.368, BodyId::projectile);
  add_particle(ps, {3, 0, 0}, {0, 0, 0}, 0.5, 0.371, BodyId::target);
  add_particle(ps, {3 + l, 0, 0}, {0, 0, 0}, 0.5, 0.372, BodyId::target);
  add_particle(ps, {4, 0, 0}, {0, 0, 2}, 2.5, 0.5, BodyId::target);  // heavy single
  add_particle(ps, {5, 0, 0}, {0, 0, -2}, 0.3, 0.2, BodyId::projectile);
  return ps;
}

TEST(FourPopulations, SortsFragmentsIntoPopulations) {
  const ParticleSet ps = mixed_set();
  const PopulationAnalysis p = four_populations(ps, find_fragments(ps, 0.024), {0, 0, 0}, kRhoS);
  // By mass: 4.0 (4 particles), 3.0 (3), 2.5 (single), 1.0, 1.0 (pairs), 0.3 (single).
  ASSERT_EQ(p.fragments.size(), 6u);
  EXPECT_EQ(p.largest.mass_kg, 4.0);
  EXPECT_EQ(p.second.mass_kg, 3.0);
  EXPECT_EQ(p.second.particles, 3u);
  EXPECT_DOUBLE_EQ(p.second.projectile_fraction, 2.0 / 3);
  EXPECT_EQ(p.power_law.fragments, 2u);  // the pairs, although a single outweighs them
  EXPECT_EQ(p.power_law.mass_kg, 2.0);
  EXPECT_EQ(p.sub_resolution.fragments, 2u);
  EXPECT_DOUBLE_EQ(p.sub_resolution.mass_kg, 2.8);
  // Mass-weighted filling factor and its extremes.
  EXPECT_DOUBLE_EQ(p.power_law.filling_factor_mean, (0.353 + 0.368 + 0.371 + 0.372) / 4);
  EXPECT_DOUBLE_EQ(p.power_law.filling_factor_min, 0.353);
  EXPECT_DOUBLE_EQ(p.power_law.filling_factor_max, 0.372);
  EXPECT_DOUBLE_EQ(p.sub_resolution.filling_factor_mean, (2.5 * 0.5 + 0.3 * 0.2) / 2.8);
  // Speed of the population's centre of mass and its size at its filling factor.
  EXPECT_DOUBLE_EQ(p.sub_resolution.speed_mps, (2.5 * 2 - 0.3 * 2) / 2.8);
  EXPECT_DOUBLE_EQ(p.largest.speed_mps, 1.0);
  const double volume = 4.0 / (0.40 * kRhoS);
  EXPECT_NEAR(p.largest.radius_m, std::cbrt(3 * volume / (4 * std::numbers::pi)), 1e-15);
  EXPECT_DOUBLE_EQ(p.sub_resolution.translational_energy_j, 0.5 * 2.5 * 4 + 0.5 * 0.3 * 4);
  EXPECT_EQ(p.sub_resolution.rotational_energy_j, 0);

  const auto records = fragment_records(p);
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[0].particles, 4u);
  EXPECT_EQ(records[3].particles, 2u);

  const FillingFactorHistogram h = power_law_filling_factor_histogram(ps, p, kRhoS);
  EXPECT_NEAR(h.lower_edge, 0.35, 1e-15);
  ASSERT_EQ(h.mass_kg.size(), 3u);  // bins [0.35, 0.36), [0.36, 0.37), [0.37, 0.38)
  EXPECT_EQ(h.mass_kg[0], 0.5);
  EXPECT_EQ(h.mass_kg[1], 0.5);
  EXPECT_EQ(h.mass_kg[2], 1.0);
}

TEST(FourPopulations, SingleParticleSecondIsSubResolution) {
  ParticleSet ps;
  for (int k = 0; k < 5; ++k) add_particle(ps, {k * 0.01, 0, 0}, {0, 0, 0}, 1.0, 0.4);
  for (int k = 0; k < 3; ++k) add_particle(ps, {1.0 + k, 0, 0}, {0, 0, 0}, 1.0, 0.4);
  const PopulationAnalysis p = four_populations(ps, find_fragments(ps, 0.024), {0, 0, 0}, kRhoS);
  EXPECT_EQ(p.largest.particles, 5u);
  EXPECT_EQ(p.second.mass_kg, 0);
  EXPECT_EQ(p.second.fragments, 0u);
  EXPECT_EQ(p.power_law.fragments, 0u);
  EXPECT_EQ(p.sub_resolution.particles, 3u);
}

TEST(FourPopulations, OrderDoesNotDependOnStorage) {
  // Equal-mass ties (the two pairs) are broken by particle id, so a permuted particle set gives
  // the same populations and the same records in the same order.
  const ParticleSet ps = mixed_set();
  ParticleSet shuffled = ps;
  std::vector<std::uint32_t> order(ps.size());
  std::iota(order.begin(), order.end(), 0u);
  std::reverse(order.begin(), order.end());
  std::swap(order[2], order[7]);
  shuffled.permute(order);
  const auto a = four_populations(ps, find_fragments(ps, 0.024), {0, 0, 0}, kRhoS);
  const auto b = four_populations(shuffled, find_fragments(shuffled, 0.024), {0, 0, 0}, kRhoS);
  ASSERT_EQ(a.fragments.size(), b.fragments.size());
  for (std::size_t k = 0; k < a.fragments.size(); ++k) {
    EXPECT_EQ(a.fragments[k].first_particle_id, b.fragments[k].first_particle_id);
    EXPECT_DOUBLE_EQ(a.fragments[k].mass_kg, b.fragments[k].mass_kg);
    EXPECT_EQ(a.kind[k], b.kind[k]);
  }
  EXPECT_DOUBLE_EQ(a.power_law.filling_factor_mean, b.power_law.filling_factor_mean);
}

TEST(EnergyBudget, HeadOnBodiesInBothFrames) {
  // Target (1000 m) at rest, projectile (300 m) at v = 2 m/s: E_lab = ½ m_p v²,
  // E_cm = ½ (m_t m_p / M) v². After a B1 bounce with fragments at chosen speeds, every final
  // term is known; the lab value also equals the König-shifted population sum.
  testing::SyntheticCollision c(1000, 0.35, 300, 0.35, 2.0);
  c.fragment(1000, 0, 0.4, {0.3, 0, 0}).fragment(0, 300, 0.4, {-0.1, 0.05, 0});
  AnalysisOptions options;
  options.linking_length_m = c.linking_length();
  const Outcome o = analyse_collision(c.result(), options);
  const double m = c.particle_mass(BodyId::target), m_t = 1000 * m, m_p = 300 * m,
               total = m_t + m_p;
  const double v_cm = m_p * 2.0 / total;
  EXPECT_NEAR(o.energy.lab_initial_j, 0.5 * m_p * 4, 1e-13 * m_p);
  EXPECT_NEAR(o.energy.initial_j, 0.5 * m_t * m_p / total * 4, 1e-13 * m_p);
  const double final_cm =
      0.5 * m_t * std::pow(0.3 - v_cm, 2) + 0.5 * m_p * (std::pow(-0.1 - v_cm, 2) + 0.05 * 0.05);
  const double final_lab = 0.5 * m_t * 0.09 + 0.5 * m_p * (0.01 + 0.0025);
  EXPECT_NEAR(o.energy.final_j, final_cm, 1e-13 * m_p);
  EXPECT_NEAR(o.energy.lab_final_j, final_lab, 1e-13 * m_p);
  EXPECT_NEAR(o.energy.dissipated_j, o.energy.initial_j - final_cm, 1e-13 * m_p);
  EXPECT_NEAR(o.energy.lab_dissipated_j, 0.5 * m_p * 4 - final_lab, 1e-13 * m_p);
  // König: E_lab = E_cm + V·P_cm + ½ M V², with P_cm = Σ m (v − V) of the final particles.
  const double p_cm_x = m_t * (0.3 - v_cm) + m_p * (-0.1 - v_cm);
  EXPECT_NEAR(o.energy.final_j + v_cm * p_cm_x + 0.5 * total * v_cm * v_cm, o.energy.lab_final_j,
              1e-12 * o.energy.lab_final_j);
  // Rigid translation of each fragment: no rotation, no vibration.
  // (zero up to the round-off of velocities differing from V_cm in the last bit).
  EXPECT_NEAR(o.largest.rotational_energy_j + o.largest.vibrational_energy_j, 0,
              1e-15 * o.largest.translational_energy_j);
  EXPECT_NEAR(o.largest.speed_mps, std::abs(0.3 - v_cm), 1e-14);
}

TEST(EnergyBudget, SpinOfTheBodiesIsInitialEnergy) {
  // docs/model.md §7: the initial energy includes the bodies' spin, carried by particle velocities.
  ParticleSet initial;
  add_particle(initial, {-0.01, 0, 0}, {0, -1, 0}, 1.0, 0.35);
  add_particle(initial, {0.01, 0, 0}, {0, 1, 0}, 1.0, 0.35);
  PopulationAnalysis none;
  const EnergyBudget e = energy_budget(initial, ParticleSet{}, ParticleSet{}, none, {0, 0, 0});
  EXPECT_DOUBLE_EQ(e.initial_j, 1.0);
  EXPECT_DOUBLE_EQ(e.lab_initial_j, 1.0);
}

}  // namespace
}  // namespace fourpop
