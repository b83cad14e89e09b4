// The rubber rings' restitution against resolution and the viscosity choices (docs/physics.md,
// "Checks that do not depend on the dust model"). The rings are linear elastic with no strength
// limit, so any energy they do not get back is numerical dissipation: this measures how much of it
// the artificial viscosity takes at the contact, and how it falls with resolution. Long: label
// `validation`, skipped by scripts/test.sh; run with
//   ctest --test-dir build -R RubberRingsRestitution --output-on-failure
// (about 20 CPU-minutes on this 2-core machine).
#include <gtest/gtest.h>

#include "physics/rubber_rings.hpp"

namespace fourpop {
namespace {

using testing::RingOutcome;
using testing::RingRun;

RingOutcome rings(int across, double alpha, double beta, bool balsara) {
  RingRun run;
  run.across = across;
  run.numerics.viscosity_alpha = alpha;
  run.numerics.viscosity_beta = beta;
  if (balsara) run.numerics.viscosity_switch = ViscositySwitch::balsara;
  run.time_limit = 0.2;
  run.stop_after_reversal = false;  // to separation + 5 ms, or the limit
  return testing::collide_rings(run);
}

// Every run must keep each ring whole, part the rings within 0.2 s, and never create energy (the
// kinetic energy at the end at most the approach energy). The restitution must rise with
// resolution at the default viscosity: the viscous share is a contact-layer effect, O(h).
TEST(RubberRingsRestitution, AgainstResolutionAndViscosity) {
  auto check = [](const RingOutcome& r) {
    EXPECT_EQ(r.components_a, 1);
    EXPECT_EQ(r.components_b, 1);
    EXPECT_TRUE(r.separated);
    EXPECT_LE(r.kinetic_fraction, 1.0);
  };
  std::vector<RingOutcome> by_resolution;
  for (int across : {4, 6, 8}) {
    by_resolution.push_back(rings(across, 1.0, 2.0, false));
    check(by_resolution.back());
  }
  EXPECT_GT(by_resolution[2].restitution, by_resolution[0].restitution);
  for (const auto& [alpha, beta, balsara] :
       {std::tuple{0.5, 1.0, false}, std::tuple{1.0, 2.0, true}, std::tuple{0.3, 0.6, true}})
    for (int across : {4, 6}) check(rings(across, alpha, beta, balsara));
}

}  // namespace
}  // namespace fourpop
