// Golden regression test of the SPH core (docs/numerics.md, "Golden regression test"): a small
// collision in contact, advanced a fixed number of steps on one thread from the deterministic
// set-up, its state and rates compared field by field against committed reference data
// (tests/data/golden_collision.txt). It guards the optimised loops (neighbour lists, pair
// loops, reductions, tensor types) against changing the results, not just the speed.
//
// Regenerate the reference (only after a deliberate change of the physics or the numerics, and
// say why in the commit) with
//   FOURPOP_REGENERATE_GOLDEN=1 build/bin/regression_sph_golden_collision_test
// which rewrites tests/data/golden_collision.txt and then compares against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_bodies.hpp"

namespace fourpop {
namespace {

const std::string kReference = std::string(FOURPOP_TEST_DATA_DIR) + "/golden_collision.txt";
constexpr int kSteps = 30;
constexpr std::uint32_t kSampleStride = 16;  // every 16th particle id is stored in full

// 1.2 cm target, 0.8 cm projectile at 6 m/s, Δx = 1.6 mm (2,288 particles), spinning and
// off-centre so that no symmetry hides an indexing error. The set-up puts the closest pair one
// Δx apart, inside the kernel support (2h = 2.4 Δx): the bodies interact from the first step,
// and within 30 steps the contact compacts plastically (φ above its initial elastic window)
// and the deviator reaches the yield stress; the artificial stress and viscosity are on.
CollisionSpec golden_spec() {
  CollisionSpec s;
  s.target.radius_m = 0.012;
  s.target.filling_factor = 0.35;
  s.target.angular_velocity_radps = {0, 20, 10};
  s.projectile.radius_m = 0.008;
  s.projectile.filling_factor = 0.45;
  s.projectile.angular_velocity_radps = {30, 0, -15};
  s.velocity_mps = 6.0;
  s.impact_parameter_m = 0.004;
  s.lattice_spacing_m = 0.0016;
  s.numerics.threads = 1;
  return s;
}

// A compared field: its name, how to read it for particle k, and its relative tolerance. The
// tolerance is applied to |value − reference| / scale, scale = max |reference| over all particles
// of that field (so components near zero are judged against the field's magnitude, not their
// own). The numbers allow reassociation round-off only: a sum of ~50 pair terms reordered (a
// half list, SIMD lanes, another neighbour order) changes a rate by ~1e-16 of Σ|terms|,
// which for accelerations and stress rates (differences of large opposing stresses) is up to
// ~1e-12 of the field's scale, and 30 steps of an elastic-plastic collision amplify it by at
// most a few orders. Any physics change (a term dropped, a factor 1.01, a pair mean
// taken from one side) moves these fields by ≥ 1e-4.
struct Field {
  const char* name;
  double tolerance;
};

// State: positions, density and porosity history at 1e-10 of scale (for x, 2e-12 m = 1e-9 Δx);
// velocity, pressure and deviator at 1e-9. Rates at 1e-8: accelerations and dS/dt are
// differences of terms ~100× their own size at the contact front, and the porosity model
// switches regime at thresholds, so a particle sitting at a threshold amplifies round-off most.
// Powers and max |μ| follow the accelerations. Measured when the SIMD pair pass on the full
// Verlet list and the EOS's exp/log powers replaced the scalar half-list code that wrote the
// file: every field within 4.5e-13 of scale (the 13 digits the sampled values are stored with),
// so the margin is > 200 for the state and > 10⁴ for rates.
const Field kFields[] = {{"x", 1e-10},
                         {"y", 1e-10},
                         {"z", 1e-10},
                         {"vx", 1e-9},
                         {"vy", 1e-9},
                         {"vz", 1e-9},
                         {"density", 1e-10},
                         {"pressure", 1e-9},
                         {"sxx", 1e-9},
                         {"syy", 1e-9},
                         {"sxy", 1e-9},
                         {"sxz", 1e-9},
                         {"syz", 1e-9},
                         {"phi0", 1e-10},
                         {"phic_plus", 1e-10},
                         {"phic_minus", 1e-10},
                         {"ax", 1e-8},
                         {"ay", 1e-8},
                         {"az", 1e-8},
                         {"density_rate", 1e-8},
                         {"sxx_rate", 1e-8},
                         {"syy_rate", 1e-8},
                         {"sxy_rate", 1e-8},
                         {"sxz_rate", 1e-8},
                         {"syz_rate", 1e-8},
                         {"max_viscous_mu", 1e-8},
                         {"sound_speed", 1e-10},
                         {"stress_power", 1e-8},
                         {"tensile_power", 1e-8},
                         {"viscous_power", 1e-8}};
constexpr std::size_t kFieldCount = std::size(kFields);

struct GoldenRun {
  std::vector<std::uint32_t> id;                        // by position in the final set
  std::vector<std::array<double, kFieldCount>> values;  // by position, in kFields order
  std::map<std::string, double> scalars;                // time, energy channels, dissipation
  bool compacted = false;
};

GoldenRun run_golden() {
  const CollisionSpec spec = golden_spec();
  const MaterialParameters material = material_preset(kDefaultMaterialPreset);
  CollisionBodies bodies = make_collision_bodies(spec, material);
  ParticleSet& p = bodies.particles;
  KickDriftKick stepper(p, material, spec.numerics);  // default options: re-sort at step 25
  for (int k = 0; k < kSteps; ++k) stepper.step(1.0);
  const SphRates& r = stepper.rates();
  GoldenRun out;
  out.id = p.id;
  out.values.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.values[i] = {p.x[i],
                     p.y[i],
                     p.z[i],
                     p.vx[i],
                     p.vy[i],
                     p.vz[i],
                     p.density[i],
                     p.pressure[i],
                     p.sxx[i],
                     p.syy[i],
                     p.sxy[i],
                     p.sxz[i],
                     p.syz[i],
                     p.history.reference_filling_factor[i],
                     p.history.critical_compression[i],
                     p.history.critical_tension[i],
                     r.ax[i],
                     r.ay[i],
                     r.az[i],
                     r.density_rate[i],
                     r.sxx_rate[i],
                     r.syy_rate[i],
                     r.sxy_rate[i],
                     r.sxz_rate[i],
                     r.syz_rate[i],
                     r.max_viscous_mu[i],
                     r.sound_speed[i],
                     r.stress_power[i],
                     r.tensile_power[i],
                     r.viscous_power[i]};
    out.compacted = out.compacted || p.history.reference_filling_factor[i] > 0.451 ||
                    (p.history.reference_filling_factor[i] > 0.351 && p.body[i] == 0);
  }
  const EnergyChannels& e = stepper.energy_channels();
  out.scalars = {{"time_s", stepper.time()},
                 {"stress_work_j", e.stress_work_j},
                 {"artificial_stress_work_j", e.artificial_stress_work_j},
                 {"viscous_work_j", e.viscous_work_j},
                 {"compaction_j", e.material.compaction_j},
                 {"von_mises_j", e.material.von_mises_j}};
  return out;
}

void write_reference(const GoldenRun& run) {
  std::ofstream f(kReference);
  ASSERT_TRUE(f) << "cannot write " << kReference;
  f << "# fourpop golden collision: " << kSteps
    << " steps, 1 thread; regenerate with "
       "FOURPOP_REGENERATE_GOLDEN=1 (tests/regression/sph_golden_collision_test.cpp)\n";
  f.precision(17);
  for (const auto& [name, value] : run.scalars) f << "scalar " << name << ' ' << value << '\n';
  // Per field over all particles: scale = max |v| and the rms, then the sampled particles.
  for (std::size_t c = 0; c < kFieldCount; ++c) {
    double max_abs = 0, sum2 = 0;
    for (const auto& v : run.values) {
      if (!std::isfinite(v[c])) continue;  // φc+ is +∞ where no compression limit applies
      max_abs = std::max(max_abs, std::abs(v[c]));
      sum2 += v[c] * v[c];
    }
    f << "norm " << kFields[c].name << ' ' << max_abs << ' '
      << std::sqrt(sum2 / double(run.values.size())) << '\n';
  }
  f << "particles " << run.values.size() << '\n';
  std::vector<std::size_t> order(run.id.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return run.id[a] < run.id[b]; });
  f.precision(13);
  for (std::size_t k : order) {
    if (run.id[k] % kSampleStride != 0) continue;
    f << "p " << run.id[k];
    for (double v : run.values[k]) f << ' ' << v;
    f << '\n';
  }
}

TEST(GoldenCollision, StateAndRatesMatchTheReference) {
  const GoldenRun run = run_golden();
  ASSERT_TRUE(run.compacted) << "the golden collision no longer reaches plastic compaction";
  if (const char* regen = std::getenv("FOURPOP_REGENERATE_GOLDEN"); regen && *regen == '1') {
    write_reference(run);
    std::cout << "[ golden ] rewrote " << kReference << '\n';
  }
  std::ifstream f(kReference);
  ASSERT_TRUE(f) << "missing " << kReference;
  std::map<std::string, double> scalars;
  std::map<std::string, std::pair<double, double>> norms;
  std::map<std::uint32_t, std::vector<double>> sampled;
  std::size_t particles = 0;
  for (std::string line; std::getline(f, line);) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    // strtod, not operator>>, so that "inf" (φc+) reads back.
    auto number = [&in] {
      std::string token;
      in >> token;
      return std::strtod(token.c_str(), nullptr);
    };
    if (tag == "scalar") {
      std::string name;
      in >> name;
      scalars[name] = number();
    } else if (tag == "norm") {
      std::string name;
      in >> name;
      const double a = number();
      norms[name] = {a, number()};
    } else if (tag == "particles") {
      in >> particles;
    } else if (tag == "p") {
      std::uint32_t id;
      in >> id;
      std::vector<double> v(kFieldCount);
      for (double& x : v) x = number();
      sampled[id] = v;
    }
  }
  ASSERT_EQ(run.values.size(), particles);
  ASSERT_EQ(norms.size(), kFieldCount);
  ASSERT_GT(sampled.size(), particles / kSampleStride - 2);

  // Scalars: the time is a sum of accepted steps, the works sums over particles and steps.
  for (const auto& [name, ref] : scalars) {
    ASSERT_TRUE(run.scalars.count(name)) << name;
    EXPECT_NEAR(run.scalars.at(name), ref, 1e-8 * std::abs(ref) + 1e-30) << name;
  }
  for (std::size_t c = 0; c < kFieldCount; ++c) {
    const Field& field = kFields[c];
    const auto [scale, rms_ref] = norms.at(field.name);
    double max_abs = 0, sum2 = 0, worst = 0;
    std::uint32_t worst_id = 0;
    for (std::size_t k = 0; k < run.values.size(); ++k) {
      const double v = run.values[k][c];
      if (std::isfinite(v)) {
        max_abs = std::max(max_abs, std::abs(v));
        sum2 += v * v;
      }
      const auto it = sampled.find(run.id[k]);
      if (it == sampled.end()) continue;
      const double ref = it->second[c];
      // A non-finite reference (φc+ = +∞) must be reproduced exactly.
      const double d = std::isfinite(ref) ? std::abs(v - ref) / (scale > 0 ? scale : 1.0)
                                          : (v == ref ? 0.0 : INFINITY);
      if (!(d <= worst)) worst = d, worst_id = run.id[k];
    }
    const double rms = std::sqrt(sum2 / double(run.values.size()));
    const double s = scale > 0 ? scale : 1.0;
    if (std::getenv("FOURPOP_GOLDEN_VERBOSE"))
      std::cout << field.name << " worst " << worst << " (id " << worst_id << "), max "
                << std::abs(max_abs - scale) / s << ", rms " << std::abs(rms - rms_ref) / s << '\n';
    EXPECT_LE(worst, field.tolerance) << field.name << ": particle id " << worst_id;
    // The all-particle norms catch a change in particles that are not sampled.
    EXPECT_LE(std::abs(max_abs - scale) / s, field.tolerance) << field.name << " max";
    EXPECT_LE(std::abs(rms - rms_ref) / s, field.tolerance) << field.name << " rms";
  }
}

}  // namespace
}  // namespace fourpop
