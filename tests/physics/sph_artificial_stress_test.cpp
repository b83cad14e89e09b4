// docs/model.md §4, artificial stress: its reference spacing is the particles' current spacing
// (m/ρ)^(1/3), not the initial Δx. A body pre-compacted from φ 0.35 to 0.5 keeps the smoothing
// length of its original lattice (h = 1.2 Δx) while its particles sit 0.89 Δx apart; a weight
// W(r)/W(Δx) would then exceed 1 for every nearest pair and, raised to n = 4, more than double
// the repulsion the correction is meant to apply at the lattice spacing.
#include <gtest/gtest.h>

#include <cmath>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/neighbour/cell_list.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "support/reference_sph_rates.hpp"

namespace fourpop {
namespace {

// The pair weight f = W(r)/W(Δp) at the nearest-neighbour distance of a lattice is exactly 1,
// whether the lattice is as built or compacted: the reference is the pair's current spacing. With
// the initial Δx as reference the compacted lattice's nearest pairs would get
// (w(0.888/1.2)/w(1/1.2))⁴ = 2.28 (M4 kernel), the several-fold repulsion of docs/model.md §4.
TEST(ArtificialStress, WeightIsOneAtTheCurrentSpacingOfACompactedLattice) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const double dx = 0.0026;
  for (double phi : {0.35, 0.5}) {
    const double spacing = dx * std::cbrt(0.35 / phi);
    ParticleSet p;
    append_body(p, lattice_sphere(0.012, spacing, kProjectileLatticeOffset), {0, 0, 0}, {0, 0, 0},
                {0, 0, 0}, phi, spacing, 1.2 * dx, BodyId::target, m);
    CellList cells;
    NeighbourList list;
    cells.build(p.x, p.y, p.z, 2 * 1.2 * dx);
    cells.neighbours(p.x, p.y, p.z, p.smoothing_length, 2.0, 1, list);
    SphOptions options;
    testing::ReferenceSphScratch work;
    SphRates rates;
    testing::reference_solid_body_rates(p, m, list, 2.0, options, {}, work, rates);
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::uint64_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        const std::uint32_t j = list.neighbours[k];
        const double r = std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]);
        if (std::abs(r - spacing) > 1e-9 * spacing) continue;
        ++nearest;
        EXPECT_NEAR(work.tensile_weight[k], 1.0, 1e-12) << "φ " << phi;
      }
    EXPECT_GT(nearest, p.size());  // every particle has nearest neighbours
  }
}

// A ball pre-compacted to φ = 0.5 (from a Δx = 2.6 mm lattice at φ = 0.35), at rest, held in a
// uniform elastic tension of half its tensile strength: its elastic branch has φ0′ slightly above
// 0.5. With a free surface the tension relaxes into a small breathing oscillation; nothing may
// fly apart. Two bounds, both from energy: the kinetic energy can never exceed the elastic energy
// stored at the start, Σ V p²/(2K) (the dust has no other source; 10 % margin for the
// viscosity-free part of the integrator error), and the particles move by the elastic strain
// (|p|/K ≈ 0.3 % of the radius, 0.03 spacings) — the bound of 0.1 spacing allows three times that.
TEST(ArtificialStress, PreCompactedBodyUnderTensionStaysTogether) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const double dx = 0.0026, phi = 0.5;
  const double spacing = dx * std::cbrt(0.35 / phi);  // compacted lattice, same particle masses
  ParticleSet p;
  append_body(p, lattice_sphere(0.02, spacing, kProjectileLatticeOffset), {0, 0, 0}, {0, 0, 0},
              {0, 0, 0}, phi, spacing, 1.2 * dx, BodyId::target, m);
  const double tension = 0.5 * tensile_strength(phi, m);
  const double reference = reference_filling_factor_through(phi, tension, m);
  ASSERT_GT(reference, phi);
  const PorosityHistory branch = branch_history(reference, m);
  ASSERT_LT(branch.critical_tension, phi);  // elastic: inside the window of its branch
  double stored = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.history.reference_filling_factor[i] = branch.reference_filling_factor;
    p.history.critical_compression[i] = branch.critical_compression;
    p.history.critical_tension[i] = branch.critical_tension;
    stored += p.mass[i] / p.density[i] * tension * tension / (2 * bulk_modulus(phi, m));
  }
  const ParticleSet start = p;
  Numerics n;
  n.threads = 2;
  ASSERT_TRUE(n.tensile_correction);
  StepperOptions options;
  options.resort_interval = 0;  // compare particles by index
  KickDriftKick stepper(p, m, n, options);
  // Five sound crossings of the diameter (c_l ≈ 30 m/s at φ = 0.5).
  const double c = std::sqrt(5.0 / 3.0 * bulk_modulus(phi, m) / (phi * 2000.0));
  const double end = 5 * 2 * 0.02 / c;
  double max_kinetic = 0;
  while (stepper.time() < end) {
    stepper.step(end - stepper.time());
    double kinetic = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      kinetic += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    max_kinetic = std::max(max_kinetic, kinetic);
  }
  double max_displacement = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    max_displacement =
        std::max(max_displacement,
                 std::hypot(p.x[i] - start.x[i], p.y[i] - start.y[i], p.z[i] - start.z[i]));
  std::printf(
      "%zu particles, %llu steps: max kinetic %.3e J of %.3e J stored, max displacement "
      "%.3f spacings\n",
      p.size(), (unsigned long long)stepper.steps(), max_kinetic, stored,
      max_displacement / spacing);
  EXPECT_GT(max_kinetic, 0.0);  // the tension did act
  EXPECT_LT(max_kinetic, 1.1 * stored);
  EXPECT_LT(max_displacement, 0.1 * spacing);
}

// A dust ball in uniform expansion v = ė r goes into tension at once and, past T(φ), expands
// plastically at p = T: its particles separate while they are in tension. There the Monaghan
// (2000) pair term is a repulsion that pushes them apart and does positive work no term of the
// model pays for (the model has no internal energy): measured +5.4e-4 J, 7.7 % of the initial
// kinetic energy in 2 ms. With R = 0 for the particles at T(φ) (the default scope `elastic`)
// what is left is the work on the particles still elastic in tension, measured +2.5e-5 J (0.35 %).
// Bounds: the default's work below 1 % of the kinetic energy and below a tenth of the published
// form's; the published form's above 1 % (the energy source the default removes). All of this
// in the paper's model read literally (tensile failure off). With the default tensile failure
// the default scope's work stays below 1 % too (measured 0.54 %; the published form's 1.6 %).
TEST(ArtificialStress, DoesLittleWorkOnDustFailingInTensionWhereThePublishedFormPumps) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const double dx = 0.0026, phi = 0.35, rate = 50.0;  // 1/s: the surface moves out at 1 m/s
  auto expand = [&](TensileCorrectionScope scope, TensileFailureCriterion failure) {
    ParticleSet p;
    append_body(p, lattice_sphere(0.02, dx, kProjectileLatticeOffset), {0, 0, 0}, {0, 0, 0},
                {0, 0, 0}, phi, dx, 1.2 * dx, BodyId::target, m);
    double kinetic = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.vx[i] = rate * p.x[i], p.vy[i] = rate * p.y[i], p.vz[i] = rate * p.z[i];
      kinetic += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    }
    Numerics n;
    n.threads = 2;
    n.tensile_correction_scope = scope;
    n.tensile_failure = failure;
    KickDriftKick stepper(p, m, n);
    const double end = 2e-3;  // s: tension reaches T after ~0.3 ms, then plastic expansion
    while (stepper.time() < end) stepper.step(end - stepper.time());
    const double work = stepper.energy_channels().artificial_stress_work_j;
    std::printf(
        "scope %s: %zu particles, %llu steps, artificial stress work %.3e J of %.3e J "
        "kinetic, expansion dissipation %.3e J\n",
        tensile_correction_scope_name(scope), p.size(), (unsigned long long)stepper.steps(), work,
        kinetic, stepper.energy_channels().material.expansion_j);
    return std::pair{work, kinetic};
  };
  const auto none = TensileFailureCriterion::none;
  const auto [elastic, kinetic] = expand(TensileCorrectionScope::elastic, none);
  const auto [all, ignored] = expand(TensileCorrectionScope::all, none);
  EXPECT_GT(all, 1e-2 * kinetic);
  EXPECT_LT(elastic, 1e-2 * kinetic);
  EXPECT_LT(elastic, 0.1 * all);
  const Numerics defaults;
  EXPECT_LT(std::abs(expand(defaults.tensile_correction_scope, defaults.tensile_failure).first),
            1e-2 * kinetic);
}

}  // namespace
}  // namespace fourpop
