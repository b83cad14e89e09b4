// The contact-neck sample (analysis/contact_neck.hpp) on two lattice blocks of different bodies
// whose facing layers are within the kernel support: the neck is exactly the particles with a
// particle of the other body within 2h̄ (counted here by brute force), and only their stresses
// enter its extremes; a list with a skin, as the integrator's Verlet list, gives the same sample.
#include <gtest/gtest.h>

#include <cmath>

#include "fourpop/analysis/contact_neck.hpp"
#include "fourpop/material/porosity_stress_update.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/neighbour/cell_list.hpp"

namespace fourpop {
namespace {

const MaterialParameters kSio2 = material_preset(kDefaultMaterialPreset);
constexpr double kDx = 0.01, kPhi = 0.35;

ParticleSet two_blocks() {
  ParticleSet p;
  for (int body = 0; body < 2; ++body)
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        for (int k = 0; k < 5; ++k) {
          const std::size_t n = p.size();
          p.resize(n + 1);
          // The projectile's block starts 1.5 Δx beyond the target's last layer.
          p.x[n] = (i + body * 5.5) * kDx, p.y[n] = j * kDx, p.z[n] = k * kDx;
          p.mass[n] = kPhi * kSio2.matrix_density_kgpm3 * kDx * kDx * kDx;
          p.density[n] = kPhi * kSio2.matrix_density_kgpm3;
          p.smoothing_length[n] = 1.2 * kDx;
          p.pressure[n] = 100.0;
          p.history.reference_filling_factor[n] = kPhi;
          p.body[n] = std::uint8_t(body);
          p.id[n] = std::uint32_t(n);
        }
  return p;
}

bool in_neck(const ParticleSet& p, std::size_t i) {
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    if (p.body[j] != p.body[i] && dx * dx + dy * dy + dz * dz < std::pow(2.4 * kDx, 2)) return true;
  }
  return false;
}

TEST(ContactNeck, TheNeckIsThePairsAcrossTheBodiesAndOnlyItsStressesCount) {
  ParticleSet p = two_blocks();
  std::size_t neck = 0, first_neck = p.size(), interior = p.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (in_neck(p, i)) {
      ++neck;
      if (first_neck == p.size()) first_neck = i;
    } else if (interior == p.size()) {
      interior = i;
    }
  }
  ASSERT_GT(neck, 0u);
  ASSERT_LT(neck, p.size());
  const double strength = -tensile_strength(kPhi, kSio2);
  // A neck particle half-way to its tensile strength, with a deviator diag(2s, −s, −s): its
  // largest principal stress is 2s − p.
  p.pressure[first_neck] = -0.5 * strength;
  p.sxx[first_neck] = 2 * 300.0, p.syy[first_neck] = -300.0;
  // An interior particle failing in tension and sheared: not part of the neck.
  p.pressure[interior] = -0.9 * strength;
  p.sxy[interior] = 5000.0;
  const ContactSample s = sample_contact(p, kSio2, 2.0, 0.25, 1);
  EXPECT_EQ(s.time_s, 0.25);
  EXPECT_EQ(s.neck_particles, neck);
  EXPECT_DOUBLE_EQ(s.min_pressure_over_tensile_strength, -0.5);
  EXPECT_NEAR(s.max_tension_over_tensile_strength, (600.0 + 0.5 * strength) / strength, 1e-12);
  EXPECT_DOUBLE_EQ(s.stored_elastic_energy_j, stored_elastic_energy(p, kSio2));
  // A list with a skin of 2 Δx (pairs up to 4.4 Δx, the blocks' gap is 1.5 Δx) also holds pairs
  // across the bodies beyond the support: the sample tests distances, so it is the same.
  CellList cells;
  cells.build(p.x, p.y, p.z, 2.4 * kDx + 2 * kDx);
  NeighbourList skinned;
  cells.neighbours(p.x, p.y, p.z, p.smoothing_length, 2.0, 1, skinned, 2 * kDx);
  ASSERT_GT(skinned.interactions(), 0u);
  const ContactSample from_list = sample_contact(p, kSio2, 2.0, 0.25, 2, &skinned);
  EXPECT_EQ(from_list.neck_particles, s.neck_particles);
  EXPECT_EQ(from_list.min_pressure_over_tensile_strength, s.min_pressure_over_tensile_strength);
  EXPECT_EQ(from_list.max_tension_over_tensile_strength, s.max_tension_over_tensile_strength);
  // Apart beyond the support: no neck, both extremes 0.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] == 1) p.x[i] += 0.1;
  const ContactSample apart = sample_contact(p, kSio2, 2.0, 0.5, 2);
  EXPECT_EQ(apart.neck_particles, 0u);
  EXPECT_EQ(apart.min_pressure_over_tensile_strength, 0.0);
  EXPECT_EQ(apart.max_tension_over_tensile_strength, 0.0);
}

}  // namespace
}  // namespace fourpop
