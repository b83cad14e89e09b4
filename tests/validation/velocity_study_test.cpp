// The seed paper's velocity study at Δx = 7.8 mm with the default numerics (docs/physics.md,
// "The velocity study"): 6 cm onto 10 cm, φ = 0.35, head-on, the paper's 20 velocities (Table 4
// of shared/docs/seed-results.tex), as scripts/velocity-study.sh runs them (v <= 1 m/s capped at
// the paper's 1.7 s, faster runs at 0.8 s, the time of its fragmentation snapshots; each ends
// once settled). Long: label
// `validation`, skipped by scripts/test.sh; run with
//   ctest --test-dir build -L validation -R VelocityStudy --output-on-failure
// (about 40 CPU-minutes on this 2-core machine with the 10-crossing settling window, two
// collisions at a time).
//
// What it asserts is what the default reproduces (docs/physics.md has the table):
// - every velocity the paper classes as sticking, 1.25 to 10.5 m/s, is STICKING;
// - 12.5 and 15 m/s are FRAGMENTATION, so the sticking–fragmentation transition lies between
//   10.5 and 12.5 m/s, as the paper's "between 11.5 and 12.5" (11.5 may go either way: the
//   paper's own 11.5 "results in the growth of the target" with a chunk broken off);
// - at least 15 of the 20 broad classes match the paper's.
// It does not assert the paper's bouncing at 0.1, 0.2 and 1.0 m/s, which the default does not
// reproduce at this resolution (the contact holds; docs/physics.md says why). The crack band's
// ε_f = δ_f/h is 0.0107 here; the committed study (docs/data/velocity-study/7p8mm) ran these
// exact specs.
#include <gtest/gtest.h>

#include <cstdio>
#include <future>
#include <string>
#include <vector>

#include "fourpop/collision.hpp"

namespace fourpop {
namespace {

struct PaperRun {
  double velocity;
  BroadClass paper;
};

const std::vector<PaperRun> kPaperStudy = {
    {0.1, BroadClass::bouncing},       {0.2, BroadClass::bouncing},
    {1.0, BroadClass::bouncing},       {1.25, BroadClass::sticking},
    {1.5, BroadClass::sticking},       {1.75, BroadClass::sticking},
    {2.0, BroadClass::sticking},       {2.2, BroadClass::sticking},
    {2.5, BroadClass::sticking},       {4.0, BroadClass::sticking},
    {5.0, BroadClass::sticking},       {6.0, BroadClass::sticking},
    {7.5, BroadClass::sticking},       {10.5, BroadClass::sticking},
    {11.5, BroadClass::fragmentation}, {12.5, BroadClass::fragmentation},
    {15.0, BroadClass::fragmentation}, {17.5, BroadClass::fragmentation},
    {25.0, BroadClass::fragmentation}, {27.5, BroadClass::fragmentation},
};

Outcome run(double velocity) {
  CollisionSpec s;
  s.target = {0.10, 0.35, {0, 0, 0}};
  s.projectile = {0.06, 0.35, {0, 0, 0}};
  s.velocity_mps = velocity;
  s.lattice_spacing_m = 0.0078;
  s.end_time_s = velocity <= 1.0 ? 1.7 : 0.8;
  s.numerics.threads = 1;
  return run_collision(s, {}, {});
}

TEST(VelocityStudy, TheDefaultReproducesThePapersStickingAndFragmentationAt7p8mm) {
  std::vector<Outcome> outcomes(kPaperStudy.size());
  // Two at a time, one thread each.
  for (std::size_t k = 0; k < kPaperStudy.size(); k += 2) {
    auto second = std::async(std::launch::async, [&, k] {
      if (k + 1 < kPaperStudy.size()) outcomes[k + 1] = run(kPaperStudy[k + 1].velocity);
    });
    outcomes[k] = run(kPaperStudy[k].velocity);
    second.get();
  }
  int matches = 0;
  for (std::size_t k = 0; k < kPaperStudy.size(); ++k) {
    const Outcome& o = outcomes[k];
    const bool match = o.classification.broad == kPaperStudy[k].paper;
    matches += match;
    std::printf("%5.2f m/s: paper %-13s here %-13s m1 %.3f m2 %.3f m_pw %.3f kg, phi1 %.3f%s\n",
                kPaperStudy[k].velocity, broad_class_name(kPaperStudy[k].paper),
                broad_class_name(o.classification.broad), o.largest.mass_kg, o.second.mass_kg,
                o.power_law.mass_kg, o.largest.filling_factor_mean, match ? "" : "  (differs)");
    const double v = kPaperStudy[k].velocity;
    if (v >= 1.25 && v <= 10.5) {
      EXPECT_EQ(o.classification.broad, BroadClass::sticking) << v;
    }
    if (v == 12.5 || v == 15.0) {
      EXPECT_EQ(o.classification.broad, BroadClass::fragmentation) << v;
    }
  }
  std::printf("%d of %zu broad classes match the paper\n", matches, kPaperStudy.size());
  EXPECT_GE(matches, 15);
}

}  // namespace
}  // namespace fourpop
