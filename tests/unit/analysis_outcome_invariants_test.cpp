// Every outcome is checked before it leaves the core; each broken invariant must be caught.
#include <gtest/gtest.h>

#include <functional>

#include "analysis_synthetic.hpp"
#include "fourpop/analysis/collision_analysis.hpp"
#include "fourpop/analysis/compensated_sum.hpp"
#include "fourpop/analysis/outcome_invariants.hpp"
#include "fourpop/error.hpp"

namespace fourpop {
namespace {

testing::SyntheticCollision fragmenting() {
  testing::SyntheticCollision c(1000, 0.35, 300, 0.35);
  c.fragment(600, 0, 0.42, {0.1, 0, 0}).fragment(250, 0, 0.41, {-0.2, 0, 0});
  c.fragment(0, 120, 0.39).fragment(40, 80, 0.39).fragment(30, 20, 0.38).fragment(20, 0, 0.38);
  c.fragment(10, 10, 0.37).fragment(8, 0, 0.37).fragment(5, 0, 0.37).fragment(2, 2, 0.36);
  c.singles(30, 65, 0.36, {0, 1, 0}).removed(5, 3, 0.35, {3, 0, 0});
  return c;
}

// Compensated, like the analysis: a naive sum of these 1300 equal masses is already off by
// 1.5e-14 relative, which is why the analysis never sums masses naively.
double initial_mass(const SimulationResult& r) {
  CompensatedSum m;
  for (const double mi : r.initial.mass) m += mi;
  return m.value();
}

Outcome valid_outcome(const testing::SyntheticCollision& c) {
  AnalysisOptions options;
  options.linking_length_m = c.linking_length();
  return analyse_collision(c.result(), options);
}

TEST(OutcomeInvariants, ValidOutcomePasses) {
  const auto c = fragmenting();
  const Outcome o = valid_outcome(c);
  EXPECT_NO_THROW(check_outcome_invariants(o, initial_mass(c.result())));
  // The masses close to round-off, far inside the 1e-12 tolerance.
  CompensatedSum total;
  for (const double m : {o.largest.mass_kg, o.second.mass_kg, o.power_law.mass_kg,
                         o.sub_resolution.mass_kg, o.removed_mass_kg}) {
    total += m;
  }
  EXPECT_NEAR(total.value(), initial_mass(c.result()), 1e-15 * initial_mass(c.result()));
}

TEST(OutcomeInvariants, EachBrokenInvariantIsCaught) {
  const auto c = fragmenting();
  const Outcome good = valid_outcome(c);
  const double m0 = initial_mass(c.result());
  const std::vector<std::pair<const char*, std::function<void(Outcome&)>>> breakages{
      {"mass lost", [](Outcome& o) { o.sub_resolution.mass_kg *= 0.999; }},
      {"mass lost at 1e-11", [](Outcome& o) { o.largest.mass_kg *= 1 - 1e-11; }},
      {"removed mass forgotten", [](Outcome& o) { o.removed_mass_kg = 0; }},
      {"second heavier than largest", [](Outcome& o) { std::swap(o.largest, o.second); }},
      {"particle count", [](Outcome& o) { ++o.final_particles; }},
      {"sub-resolution not single", [](Outcome& o) { ++o.sub_resolution.particles; }},
      {"power-law fragment count", [](Outcome& o) { ++o.power_law.fragments; }},
      {"fragment record missing", [](Outcome& o) { o.fragments.pop_back(); }},
      {"fragment records out of order",
       [](Outcome& o) { std::swap(o.fragments.front(), o.fragments.back()); }},
      {"energy not the population sum", [](Outcome& o) { o.largest.rotational_energy_j += 1e-6; }},
      {"dissipated inconsistent", [](Outcome& o) { o.energy.dissipated_j += 1e-6; }},
      {"negative energy", [](Outcome& o) { o.power_law.vibrational_energy_j = -1; }},
      {"filling factor mean outside range", [](Outcome& o) { o.largest.filling_factor_min = 0.5; }},
      {"projectile fraction above 1", [](Outcome& o) { o.second.projectile_fraction = 1.5; }},
      {"mass transfer beyond m1",
       [](Outcome& o) { o.mass_transfer.projectile_mass_in_largest_kg = 2 * o.largest.mass_kg; }},
      {"histogram mass", [](Outcome& o) { o.power_law_filling_factor.mass_kg[0] *= 2; }},
      {"non-finite", [](Outcome& o) { o.sub_resolution.speed_mps = std::nan(""); }},
  };
  for (const auto& [what, breakage] : breakages) {
    Outcome o = good;
    breakage(o);
    EXPECT_THROW(check_outcome_invariants(o, m0), InvariantViolation) << what;
  }
}

TEST(OutcomeInvariants, AnalysisRefusesAStateThatLostAParticle) {
  // A final state missing one particle (a simulator bug) never yields an outcome.
  auto c = fragmenting();
  SimulationResult& r = c.mutable_result();
  r.particles.resize(r.particles.size() - 1);
  AnalysisOptions options;
  options.linking_length_m = c.linking_length();
  EXPECT_THROW(analyse_collision(r, options), InvariantViolation);
}

}  // namespace
}  // namespace fourpop
