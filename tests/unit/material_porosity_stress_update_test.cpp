// The per-particle material update (docs/model.md §3) with and without its K(φ0′) cache: the
// cache must change no value, bit for bit, on elastic, compacting and expanding particles,
// across committed and uncommitted updates, and after the set is reordered (stale entries).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fourpop/material/porosity_stress_update.hpp"

namespace fourpop {
namespace {

const MaterialParameters kSio2 = material_preset(kDefaultMaterialPreset);

// Particles at φ0′ = 0.35 taken to filling factors from tension through elastic to compaction,
// with some shear so that the von Mises limit acts on a few.
ParticleSet dust(std::size_t n) {
  ParticleSet p;
  p.resize(n);
  const PorosityHistory start = initial_porosity_history(0.35, kSio2);
  for (std::size_t i = 0; i < n; ++i) {
    const double phi = 0.30 + 0.2 * double(i) / double(n - 1);  // 0.30 … 0.50
    p.density[i] = phi * kSio2.matrix_density_kgpm3;
    p.mass[i] = 1e-3;
    p.history.reference_filling_factor[i] = start.reference_filling_factor;
    p.history.critical_compression[i] = start.critical_compression;
    p.history.critical_tension[i] = start.critical_tension;
    p.sxx[i] = 50.0 * double(i % 7), p.sxy[i] = 30.0 * double(i % 5);
    p.id[i] = std::uint32_t(i);
  }
  return p;
}

void expect_same_state(const ParticleSet& a, const ParticleSet& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.pressure[i], b.pressure[i]) << i;
    EXPECT_EQ(a.history.reference_filling_factor[i], b.history.reference_filling_factor[i]) << i;
    EXPECT_EQ(a.history.critical_compression[i], b.history.critical_compression[i]) << i;
    EXPECT_EQ(a.history.critical_tension[i], b.history.critical_tension[i]) << i;
    EXPECT_EQ(a.sxx[i], b.sxx[i]) << i;
    EXPECT_EQ(a.sxy[i], b.sxy[i]) << i;
  }
}

TEST(PorosityStressUpdate, MaterialCacheChangesNoValue) {
  const MaterialUpdate model(kSio2, VonMisesRule::radial_return);
  ParticleSet plain = dust(200), cached = dust(200);
  MaterialCache cache;
  auto step = [&](ParticleSet& p, MaterialCache* c, MaterialDissipation& lost) {
    const std::vector<double> density = p.density, pressure = p.pressure;
    for (double& rho : p.density) rho *= 1.002;  // a little further along each path
    update_pressure_and_yield(p, model, {}, false, 1, c);
    const StepStart start{density, pressure};
    update_pressure_and_yield(p, model, {}, true, 1, c, &start, &lost);
  };
  MaterialDissipation lost_plain, lost_cached;
  for (int k = 0; k < 6; ++k) {
    step(plain, nullptr, lost_plain);
    step(cached, &cache, lost_cached);
    expect_same_state(plain, cached);
    // Reordered every other step, the cache's entries no longer belong to their particles.
    if (k % 2 == 1) continue;
    std::vector<std::uint32_t> order(plain.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = std::uint32_t(order.size() - 1 - i);
    plain.permute(order);
    cached.permute(order);
  }
  EXPECT_EQ(lost_plain.compaction_j, lost_cached.compaction_j);
  EXPECT_EQ(lost_plain.expansion_j, lost_cached.expansion_j);
  EXPECT_EQ(lost_plain.elastic_residual_j, lost_cached.elastic_residual_j);
  EXPECT_EQ(lost_plain.von_mises_j, lost_cached.von_mises_j);
  // The path did take particles through both plastic regimes.
  EXPECT_GT(lost_plain.compaction_j, 0);
  EXPECT_NE(lost_plain.expansion_j, 0);
}

// docs/model.md §3, the J2 convention: a deviator inside the yield surface of J2 = ½ S:S
// (sqrt(3 J2) = 0.9 Y) is left alone by the radial return and the squared factor, and cut by the
// paper's printed rule, the squared factor with J2 = S:S, by f = Y² / (3 · 2 J2) = 1/(2 · 0.81);
// the booked shear energy is V (1 − f²) J2 / (2μ) with the invariant J2 = ½ S:S.
TEST(PorosityStressUpdate, TheFullJ2ConventionYieldsAtYOverRootTwo) {
  const double phi = 0.35;
  const double y = shear_strength(phi, kSio2);
  const double mu = shear_modulus(phi, kSio2);
  const double j2 = std::pow(0.9 * y, 2) / 3.0;
  const double sxy = std::sqrt(j2);  // J2 = ½ S:S = sxy² for a pure shear
  auto one_particle = [&] {
    ParticleSet p = dust(2);
    p.density[0] = phi * kSio2.matrix_density_kgpm3;
    p.sxx[0] = 0, p.sxy[0] = sxy;
    p.resize(1);
    return p;
  };
  for (VonMisesRule rule : {VonMisesRule::radial_return, VonMisesRule::squared_factor,
                            VonMisesRule::squared_factor_full_j2}) {
    const MaterialUpdate model(kSio2, rule);
    ParticleSet p = one_particle();
    const std::vector<double> density = p.density, pressure = p.pressure;
    const StepStart start{density, pressure};
    MaterialDissipation lost;
    update_pressure_and_yield(p, model, {}, true, 1, nullptr, &start, &lost);
    const double f = rule == VonMisesRule::squared_factor_full_j2 ? 1.0 / (2 * 0.81) : 1.0;
    EXPECT_NEAR(p.sxy[0], f * sxy, 1e-12 * sxy) << von_mises_rule_name(rule);
    const double volume = p.mass[0] / p.density[0];
    EXPECT_NEAR(lost.von_mises_j, volume * (1 - f * f) * j2 / (2 * mu), 1e-12 * volume * j2 / mu)
        << von_mises_rule_name(rule);
  }
  EXPECT_EQ(von_mises_rule_from_name("squared_factor_full_j2"),
            VonMisesRule::squared_factor_full_j2);
}

}  // namespace
}  // namespace fourpop
