// docs/model.md §9: colliding elastic rubber rings (Monaghan 2000; Gray, Monaghan & Swift 2001)
// rebound intact when the tensile-instability correction is on.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_bodies.hpp"

namespace fourpop {
namespace {

// A linear elastic solid through the porosity code path: γ = 0 makes K = K0 constant, and
// p_m = 10¹² Pa and T = −10²⁰ Pa put both plastic branches and the shear yield out of reach,
// so p = K0 (φ/φ0′ − 1) for every strain the rings see. K0 and μ/K are the dust's at φ = 0.35
// (c_l = 17.8 m/s).
MaterialParameters rubber() {
  MaterialParameters m = material_preset(kDefaultMaterialPreset);
  apply_material_overrides(m, {{"bulk_modulus_exponent", 0.0},
                               {"bulk_modulus_rbd_pa", 1.334e5},
                               {"compressive_mean_pressure_pa", 1e12},
                               {"tensile_strength_offset", 20.0}});
  return m;
}

struct RingOutcome {
  int components_a = 0, components_b = 0;
  double velocity_a = 0, velocity_b = 0;  // centre-of-mass x velocities at the end
  bool touched = false, separated = false;
  double max_strain = 0;
};

// The stepper's list is a half Verlet list with a skin: a listed pair interacts only within the
// kernel support |r| < 2h̄.
bool in_support(const ParticleSet& p, std::size_t i, std::size_t j) {
  const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
  const double support = p.smoothing_length[i] + p.smoothing_length[j];
  return dx * dx + dy * dy + dz * dz < support * support;
}

int components(const ParticleSet& p, const NeighbourList& list, std::uint8_t body) {
  std::vector<std::uint32_t> parent(p.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.body[i] != body) continue;
    for (std::uint32_t j : list.row(i))
      if (p.body[j] == body && in_support(p, i, j)) parent[find(std::uint32_t(i))] = find(j);
  }
  int count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] == body && find(std::uint32_t(i)) == i) ++count;
  return count;
}

// Two annular discs (r 3–4 cm, 1 cm thick, Δx = 2.5 mm, 1,400 particles each) approach at
// ±0.059 c_l each, as in Monaghan (2000). Run until they have touched and separated again.
RingOutcome collide_rings(bool tensile_correction) {
  const MaterialParameters m = rubber();
  const double dx = 0.0025, r_in = 0.03, r_out = 0.04, phi = 0.35;
  std::vector<Vec3> ring;
  const int n = int(std::ceil(r_out / dx)) + 1;
  double outermost = 0;
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j)
      for (int k = 0; k < 4; ++k) {
        const double x = (i + 0.5) * dx, y = (j + 0.5) * dx, r = std::hypot(x, y);
        if (r >= r_in && r <= r_out) ring.push_back({x, y, (k - 1.5) * dx}), outermost = std::max(outermost, r);
      }
  const double c = std::sqrt((1.334e5 + 4.0 / 3.0 * 0.5 * 1.334e5) / (phi * 2000.0));
  const double speed = 0.059 * c;
  const double half_gap = outermost + 0.5 * dx;
  ParticleSet p;
  std::vector<Vec3> a = ring, b = ring;
  for (Vec3& q : a) q[0] -= half_gap;
  for (Vec3& q : b) q[0] += half_gap;
  append_body(p, a, {-half_gap, 0, 0}, {speed, 0, 0}, {0, 0, 0}, phi, dx, 1.2 * dx,
              BodyId::target, m);
  append_body(p, b, {half_gap, 0, 0}, {-speed, 0, 0}, {0, 0, 0}, phi, dx, 1.2 * dx,
              BodyId::projectile, m);
  Numerics numerics;
  numerics.threads = 2;
  numerics.tensile_correction = tensile_correction;
  KickDriftKick stepper(p, m, numerics);
  RingOutcome out;
  double reversed_at = -1;
  const double limit = 0.09;  // s: contact at once, reversal after ~40–60 ms at this resolution
  while (stepper.time() < limit) {
    stepper.step(limit);
    bool contact = false;
    const NeighbourList& list = stepper.neighbour_list();
    for (std::size_t i = 0; i < p.size() && !contact; ++i)
      for (std::uint32_t j : list.row(i))
        if (p.body[j] != p.body[i] && in_support(p, i, j)) {
          contact = true;
          break;
        }
    for (double rho : p.density) out.max_strain = std::max(out.max_strain, std::abs(rho / 700.0 - 1));
    if (contact) out.touched = true;
    if (out.touched && !contact) out.separated = true;
    // Stop 5 ms after ring A's centre of mass turned round (the rebound).
    double momentum = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.body[i] == std::uint8_t(BodyId::target)) momentum += p.mass[i] * p.vx[i];
    if (momentum < 0 && reversed_at < 0) reversed_at = stepper.time();
    if (reversed_at > 0 && stepper.time() > reversed_at + 0.005) break;
  }
  out.components_a = components(p, stepper.neighbour_list(), std::uint8_t(BodyId::target));
  out.components_b = components(p, stepper.neighbour_list(), std::uint8_t(BodyId::projectile));
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] == std::uint8_t(BodyId::target)) out.velocity_a += p.mass[i] * p.vx[i], ma += p.mass[i];
    else out.velocity_b += p.mass[i] * p.vx[i], mb += p.mass[i];
  out.velocity_a /= ma;
  out.velocity_b /= mb;
  std::printf("tensile correction %s: touched %d separated %d at %.1f ms, components %d/%d, "
              "v_a = %.3f, v_b = %.3f m/s (approach ±%.3f), max |Δρ/ρ| %.3f, %llu steps\n",
              tensile_correction ? "on" : "off", out.touched, out.separated,
              stepper.time() * 1e3, out.components_a, out.components_b, out.velocity_a,
              out.velocity_b, speed, out.max_strain, (unsigned long long)stepper.steps());
  return out;
}

// Pass: the rings touched, each is still one connected body (friends within the kernel support)
// after the impact, and each moves back the way it came (a rebound: the centre-of-mass velocity
// reversed). Qualitative outcomes, as in the papers: rings that fracture or clump through the
// tensile instability fail the component check. At 4 particles across the ring (the papers use
// 10 in 2D) the artificial viscosity (α = 1, β = 2) takes most of the energy, so the rings
// rebound slowly (turning round after ~40–60 ms) and the restitution is printed, not asserted.
TEST(RubberRings, ReboundIntactWithTensileCorrection) {
  const RingOutcome r = collide_rings(true);
  EXPECT_TRUE(r.touched);
  EXPECT_EQ(r.components_a, 1);
  EXPECT_EQ(r.components_b, 1);
  EXPECT_LT(r.velocity_a, 0.0);
  EXPECT_GT(r.velocity_b, 0.0);
}

// The control that makes the test above mean something: the same collision without the
// correction suffers the tensile instability (measured: each ring breaks into 3 pieces), so an
// intact rebound is the correction's doing, not the set-up's. This is what decides the default
// numerics.tensile_correction = true (docs/numerics.md).
TEST(RubberRings, WithoutTheCorrectionTheRingsBreakUp) {
  const RingOutcome r = collide_rings(false);
  EXPECT_TRUE(r.touched);
  EXPECT_GT(r.components_a + r.components_b, 2);
}

}  // namespace
}  // namespace fourpop
