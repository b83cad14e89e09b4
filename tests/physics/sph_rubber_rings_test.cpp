// docs/model.md §9: colliding elastic rubber rings (Monaghan 2000; Gray, Monaghan & Swift 2001)
// rebound intact when the tensile-instability correction is on.
#include <gtest/gtest.h>

#include "physics/rubber_rings.hpp"

namespace fourpop {
namespace {

using testing::RingOutcome;
using testing::RingRun;

RingOutcome collide_rings(bool tensile_correction) {
  RingRun run;
  run.numerics.tensile_correction = tensile_correction;
  return testing::collide_rings(run);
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
