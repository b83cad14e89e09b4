// docs/model.md §5: lattice spheres, placement, velocities, spin, per-particle initial state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_bodies.hpp"

namespace fourpop {
namespace {

CollisionSpec paper_spec(double r_t, double r_p, double phi_t, double phi_p) {
  CollisionSpec s;
  s.target.radius_m = r_t;
  s.target.filling_factor = phi_t;
  s.projectile.radius_m = r_p;
  s.projectile.filling_factor = phi_p;
  s.velocity_mps = 1.0;
  s.lattice_spacing_m = 0.0026;
  s.end_time_s = 0.01;
  return s;
}

// docs/model.md §1: a count within 0.1 % of the paper's is right (the exact count depends on how
// the lattice meets the sphere).
TEST(CollisionBodies, PaperParticleCountsWithinOnePerMille) {
  const std::vector<Vec3> target = lattice_sphere(0.10, 0.0026, kTargetLatticeOffset);
  const std::vector<Vec3> projectile = lattice_sphere(0.06, 0.0026, kProjectileLatticeOffset);
  const std::vector<Vec3> small = lattice_sphere(0.02, 0.0026, kProjectileLatticeOffset);
  EXPECT_NEAR(double(target.size()), 238238.0, 238.238);
  EXPECT_NEAR(double(projectile.size()), 51477.0, 51.477);
  EXPECT_NEAR(double(small.size()), 1905.0, 1.905);
}

// Masses N·φ ρ_s Δx³ against docs/model.md §1's table, to one unit of its last quoted digit: the
// table truncates (the paper's own 238,238 particles at φ = 0.55 give 4.606 kg, quoted 4.60).
TEST(CollisionBodies, PaperMassesToTheTablesDigits) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  struct Row {
    double r_t, r_p, phi, target_kg, projectile_kg, unit_t, unit_p;
  };
  for (const Row& row : {Row{0.10, 0.06, 0.35, 2.93, 0.63, 0.01, 0.01},
                         Row{0.10, 0.02, 0.35, 2.93, 0.023, 0.01, 0.001},
                         Row{0.10, 0.02, 0.55, 4.60, 0.037, 0.01, 0.001}}) {
    const CollisionBodies b =
        make_collision_bodies(paper_spec(row.r_t, row.r_p, row.phi, row.phi), m);
    double mt = 0, mp = 0;
    for (std::size_t i = 0; i < b.particles.size(); ++i)
      (b.particles.body[i] == std::uint8_t(BodyId::target) ? mt : mp) += b.particles.mass[i];
    EXPECT_NEAR(mt, row.target_kg, row.unit_t) << row.phi;
    EXPECT_NEAR(mp, row.projectile_kg, row.unit_p) << row.phi;
  }
}

TEST(CollisionBodies, PlacementVelocitiesAndState) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  CollisionSpec s = paper_spec(0.02, 0.012, 0.35, 0.40);
  s.impact_parameter_m = 0.007;
  s.velocity_mps = 3.0;
  s.numerics.smoothing_length_factor = 1.3;
  s.projectile.angular_velocity_radps = {0, 0, 40};
  const CollisionBodies b = make_collision_bodies(s, m);
  const ParticleSet& p = b.particles;
  ASSERT_EQ(p.size(), b.target_particles + b.projectile_particles);
  const double dx = s.lattice_spacing_m;
  // Closest pair exactly Δx apart at best, never closer (brute force over all pairs).
  double closest = 1e9;
  for (std::size_t i = 0; i < b.target_particles; ++i)
    for (std::size_t j = b.target_particles; j < p.size(); ++j)
      closest = std::min(closest, std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]));
  EXPECT_NEAR(closest, dx, 1e-12);
  EXPECT_NEAR(b.projectile_centre[1], 0.007, 1e-15);
  EXPECT_NEAR(std::hypot(b.projectile_centre[0], b.projectile_centre[1]) - (0.02 + 0.012), 0.0,
              2 * dx);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool target = i < b.target_particles;
    ASSERT_EQ(p.body[i], std::uint8_t(target ? BodyId::target : BodyId::projectile));
    ASSERT_EQ(p.id[i], i);
    const double phi = target ? 0.35 : 0.40;
    EXPECT_DOUBLE_EQ(p.density[i], phi * 2000.0);
    EXPECT_DOUBLE_EQ(p.mass[i], phi * 2000.0 * dx * dx * dx);
    EXPECT_DOUBLE_EQ(p.smoothing_length[i], 1.3 * dx);
    EXPECT_EQ(p.pressure[i], 0.0);
    EXPECT_EQ(p.sxx[i], 0.0);
    EXPECT_DOUBLE_EQ(p.history.reference_filling_factor[i], phi);
    if (target) {
      EXPECT_EQ(p.vx[i], 0.0);
      EXPECT_EQ(p.vy[i], 0.0);
    } else {
      // v = (−v0, 0, 0) + ω × (r − c) with ω along z.
      const double rx = p.x[i] - b.projectile_centre[0], ry = p.y[i] - b.projectile_centre[1];
      EXPECT_NEAR(p.vx[i], -3.0 - 40 * ry, 1e-12);
      EXPECT_NEAR(p.vy[i], 40 * rx, 1e-12);
      EXPECT_EQ(p.vz[i], 0.0);
    }
  }
  // The projectile lattice is the target's shifted by Δx/2 in y and z (b is a multiple of
  // nothing in particular, so compare modulo the spacing after removing b).
  const std::size_t j = b.target_particles;
  const double fy = std::remainder(p.y[j] - 0.007 - p.y[0], dx);
  const double fz = std::remainder(p.z[j] - p.z[0], dx);
  EXPECT_NEAR(std::abs(fy), 0.5 * dx, 1e-12);
  EXPECT_NEAR(std::abs(fz), 0.5 * dx, 1e-12);
}

// Head-on: the closest pair (found here by brute force over all pairs) is exactly Δx apart.
TEST(CollisionBodies, HeadOnBodiesStartOneSpacingApart) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const CollisionBodies b = make_collision_bodies(paper_spec(0.02, 0.01, 0.35, 0.35), m);
  const ParticleSet& p = b.particles;
  const double dx = 0.0026;
  double closest = 1e9;
  for (std::size_t i = 0; i < b.target_particles; ++i)
    for (std::size_t j = b.target_particles; j < p.size(); ++j)
      closest = std::min(closest, std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]));
  EXPECT_NEAR(closest, dx, 1e-12);
}

}  // namespace
}  // namespace fourpop
