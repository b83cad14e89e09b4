// A bar of dust pulled apart at a constant rate: its tension is capped at T(φ) and, given the
// energy to open a neck, it parts (docs/model.md §3, the tension branch; docs/physics.md, "Checks
// that do not depend on the collision"). This is the failure the four populations are made of,
// tested without a collision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "periodic_images.hpp"

namespace fourpop {
namespace {

struct Pull {
  double peak_tension = 0;   // max over time of −(mean p of the middle layers), Pa
  double yield_time = -1;    // s: first committed state with a particle on the tension branch
  double separated_at = -1;  // s: the bar is two pieces (friends within the kernel support)
  double gap_at = 0;         // m: where (largest x gap between neighbouring layers' means)
  double final_tension = 0;  // −(mean p of the middle layers) at the end, Pa
  double failed = 0;         // fraction of the particles failed in tension at the end
};

// A column of dust at φ0 = 0.35 along x (10 cm, Δx = 2 mm), periodic in y and z (4 Δx), set in
// uniform stretch v = ė x with its ends moving apart at ±v_end, ends free. Shear is off (μ/K = 0,
// a material override through the same code path), so the axial stress is −p and the state is
// uniaxial strain with c = sqrt(K/ρ) = 13.8 m/s. The tension grows uniformly at K ė until the
// release waves from the free ends arrive (L/2c = 3.6 ms in the middle), which would cap it at
// ρ c v_end; the dust's tension branch caps it first, at |T(φc−)| = 2,042 Pa for the branch of φ0
// (φc− = 0.3446, docs/model.md §3 table), after a strain of 1.54 %. Beyond, the dust expands
// plastically at p = T(φ).
Pull pull_bar(double tensile_strength_offset, double end_speed,
              std::optional<double> failure_strain = std::nullopt) {
  MaterialParameters m = material_preset(kDefaultMaterialPreset);
  apply_material_overrides(
      m, {{"shear_to_bulk_ratio", 0.0}, {"tensile_strength_offset", tensile_strength_offset}});
  const double dx = 0.002, phi0 = 0.35;
  const int nx = 50, ny = 4;
  const double half_length = 0.5 * nx * dx, rate = end_speed / half_length;
  std::vector<Vec3> at;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < ny; ++k)
        at.push_back({(i + 0.5) * dx - half_length, (j + 0.5) * dx, (k + 0.5) * dx});
  ParticleSet p;
  append_body(p, at, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, phi0, dx, 1.2 * dx, BodyId::target, m);
  const std::size_t real = p.size();
  for (std::size_t i = 0; i < real; ++i) p.vx[i] = rate * p.x[i];
  const auto images = testing::add_periodic_images(p, real, {1.0, ny * dx, ny * dx},
                                                   {false, true, true}, 2.4 * dx * 1.01);
  const std::size_t per_layer = std::size_t(ny * ny);
  StepperOptions options;
  options.resort_interval = 0;
  options.prescribed.assign(p.size(), 1);
  for (std::size_t i = 0; i < real; ++i) options.prescribed[i] = 0;
  options.boundary_update = [&](ParticleSet& s) { images.refresh(s); };
  Numerics n;
  n.threads = 2;
  // The paper's model unless a failure strain is given (docs/model.md §3, tensile failure).
  n.tensile_failure =
      failure_strain ? TensileFailureCriterion::expansion : TensileFailureCriterion::none;
  if (failure_strain) n.tensile_failure_strain = *failure_strain;
  KickDriftKick stepper(p, m, n, options);

  // Two pieces: union-find of the real particles over pairs within the support 2h (y and z
  // distances taken across the periodic faces).
  auto pieces = [&]() {
    std::vector<std::uint32_t> parent(real);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    const double support = 2 * 1.2 * dx, period = ny * dx;
    for (std::size_t i = 0; i < real; ++i)
      for (std::size_t j = i + 1; j < real; ++j) {
        const double ddx = p.x[i] - p.x[j];
        if (std::abs(ddx) >= support) continue;
        double ddy = std::abs(p.y[i] - p.y[j]), ddz = std::abs(p.z[i] - p.z[j]);
        ddy = std::min(ddy, period - ddy), ddz = std::min(ddz, period - ddz);
        if (ddx * ddx + ddy * ddy + ddz * ddz < support * support)
          parent[find(std::uint32_t(i))] = find(std::uint32_t(j));
      }
    int count = 0;
    for (std::size_t i = 0; i < real; ++i) count += find(std::uint32_t(i)) == i;
    return count;
  };

  Pull out;
  const double end = 0.04;  // s
  const std::size_t middle = std::size_t(nx / 2 - 2) * per_layer;
  int step = 0;
  while (stepper.time() < end) {
    stepper.step(end - stepper.time());
    double mean = 0;
    for (std::size_t i = middle; i < middle + 4 * per_layer; ++i) mean += p.pressure[i];
    out.peak_tension = std::max(out.peak_tension, -mean / double(4 * per_layer));
    out.final_tension = -mean / double(4 * per_layer);
    if (out.yield_time < 0)
      for (std::size_t i = 0; i < real; ++i)
        if (at_tensile_yield(p.pressure[i], p.density[i] / m.matrix_density_kgpm3, m)) {
          out.yield_time = stepper.time();
          break;
        }
    if (++step % 10 == 0 && pieces() > 1) {
      out.separated_at = stepper.time();
      std::vector<double> x(std::size_t(nx), 0.0);
      for (std::size_t i = 0; i < real; ++i) x[(i - 0) / per_layer] += p.x[i] / double(per_layer);
      double widest = 0;
      for (std::size_t l = 1; l < x.size(); ++l)
        if (x[l] - x[l - 1] > widest)
          widest = x[l] - x[l - 1], out.gap_at = 0.5 * (x[l] + x[l - 1]);
      break;
    }
  }
  for (std::size_t i = 0; i < real; ++i)
    out.failed +=
        failure_strain && p.history.tensile_plastic_strain[i] > *failure_strain ? 1.0 : 0.0;
  out.failed /= double(real);
  std::printf(
      "end speed %.1f m/s, T offset %.1f: peak tension %.1f Pa, first yield at %.2f ms, "
      "separated at %.2f ms, at x = %.1f mm, final tension %.1f Pa, failed %.3f, %llu steps\n",
      end_speed, tensile_strength_offset, out.peak_tension, out.yield_time * 1e3,
      out.separated_at * 1e3, out.gap_at * 1e3, out.final_tension, out.failed,
      (unsigned long long)stepper.steps());
  return out;
}

// Pass, at v_end = 1 m/s (ė = 20/s): the peak tension of the middle of the bar is |T(φc−)| =
// 2,042 Pa within 5 % (the tension branch caps p at T; the margin is for the artificial stress and
// the averaging over four layers), and the first particle reaches the branch after the elastic
// stretch, 0.77 ms (between 0.5 and 1.5 ms). Passing T starts plastic expansion, not a crack:
// T(φ) never vanishes (|T(0)| = 631 Pa), so the dust parts only where its particles move out of
// each other's kernel support, which takes about |T| (2h − Δx) ≈ 5 J/m² in one neck, and here the
// expansion spreads over the whole middle (φ 0.35 → 0.33) while the halves, with 11.7 J/m² of
// kinetic energy, are stopped and pulled back within 40 ms. At v_end = 2 m/s (4 × the energy) the
// bar parts in its middle half. The control is that bar with a tensile strength 100 times larger
// (offset 4.8 instead of 2.8): its tension peaks at the elastic ρ c v_end = 19.3 kPa (within 15 %:
// the release waves are smeared over ~2h) and it stays whole, so the parting is the tension
// branch's doing, not the SPH tensile instability.
TEST(BarPull, TensionCapsAtTheTensileStrengthAndAFastEnoughPullParts) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const double limit = -tensile_strength(branch_history(0.35, m).critical_tension, m);
  const Pull slow = pull_bar(m.tensile_strength_offset, 1.0);
  EXPECT_NEAR(slow.peak_tension / limit, 1.0, 0.05) << "|T(φc−)| = " << limit << " Pa";
  EXPECT_GT(slow.yield_time, 0.5e-3);
  EXPECT_LT(slow.yield_time, 1.5e-3);
  EXPECT_LT(slow.separated_at, 0.0) << "parted at " << slow.separated_at << " s";
  const Pull fast = pull_bar(m.tensile_strength_offset, 2.0);
  EXPECT_NEAR(fast.peak_tension / limit, 1.0, 0.05);
  EXPECT_GT(fast.separated_at, fast.yield_time);
  EXPECT_LT(std::abs(fast.gap_at), 0.025);
  const Pull strong = pull_bar(m.tensile_strength_offset + 2.0, 2.0);
  const double rho = 0.35 * m.matrix_density_kgpm3;
  const double elastic = rho * std::sqrt(bulk_modulus(0.35, m) / rho) * 2.0;
  EXPECT_NEAR(strong.peak_tension / elastic, 1.0, 0.15) << "ρ c v_end = " << elastic << " Pa";
  EXPECT_LT(strong.separated_at, 0.0) << "the strong bar parted at " << strong.separated_at;
}

// With tensile failure (docs/model.md §3, "Tensile failure", ε_f = 0.01), the same slow pull:
// the tension still caps at |T(φc−)| within 5 % at the same first yield (failure changes nothing
// before it), but the stretch is uniform, so every layer expands past its yield and, ε_f later,
// fails: at 40 ms the middle carries no tension (below 2 % of |T|; without failure the halves
// are still pulled back, 160 Pa) and most of the bar (measured: 68 %) has failed. It does not
// "part" by the support test in that time: cohesionless dust spreads at the stretch rate, and
// its particles stay within 2h of each other for ~70 ms.
TEST(BarPull, WithTensileFailureTheSlowPullLeavesDustThatCarriesNoTension) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  const double limit = -tensile_strength(branch_history(0.35, m).critical_tension, m);
  const Pull slow = pull_bar(m.tensile_strength_offset, 1.0, 0.01);
  EXPECT_NEAR(slow.peak_tension / limit, 1.0, 0.05) << "|T(φc−)| = " << limit << " Pa";
  EXPECT_GT(slow.yield_time, 0.5e-3);
  EXPECT_LT(slow.yield_time, 1.5e-3);
  EXPECT_LT(std::abs(slow.final_tension), 0.02 * limit);
  EXPECT_GT(slow.failed, 0.5);
}

}  // namespace
}  // namespace fourpop
