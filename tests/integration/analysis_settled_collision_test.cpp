// Settled outcomes on real runs (docs/model.md §8): a tiny collision with the end time left to the
// code runs until it settles, well before its automatic cap; the same collision with an end time
// far too short stops at the cap, UNRESOLVED, with the reason; a cancelled run gives no outcome.
#include <gtest/gtest.h>

#include <stop_token>

#include "fourpop/analysis/settling.hpp"
#include "fourpop/collision.hpp"
#include "fourpop/error.hpp"
#include "fourpop/material/material_parameters.hpp"

namespace fourpop {
namespace {

// 1.6 cm target, 1.2 cm projectile, Δx = 4 mm (a few hundred particles), head-on at 1 m/s:
// the same bodies as analysis_small_collision_test, a gentle hit-and-stick.
CollisionSpec small_spec() {
  CollisionSpec spec;
  spec.target = {0.016, 0.35, {0, 0, 0}};
  spec.projectile = {0.012, 0.35, {0, 0, 0}};
  spec.velocity_mps = 1.0;
  spec.lattice_spacing_m = 0.004;
  spec.numerics.threads = 1;
  return spec;  // end_time_s unset: the automatic cap
}

TEST(SettledCollision, ASmallRunSettlesBeforeItsCap) {
  const CollisionSpec spec = small_spec();
  std::string last_state;
  bool saw_contact = false;
  const Outcome o = run_collision(
      spec,
      [&](const SimulationProgress& p) {
        last_state = p.settling;
        saw_contact = saw_contact || p.settling == "contact";
      },
      std::stop_token{});

  const double cap = default_end_time_cap_s(spec, material_preset(spec.material.preset));
  EXPECT_DOUBLE_EQ(o.end_time_cap_s, cap);
  ASSERT_TRUE(o.settled) << o.classification.reason;
  EXPECT_EQ(o.stop_reason, StopReason::settled);
  EXPECT_EQ(o.not_settled_reason, NotSettledReason::none);
  // It stopped at the settled check: simulated time is that check's time, and a full window
  // (and at least one window of minimum time) lies behind it.
  EXPECT_DOUBLE_EQ(o.diagnostics.simulated_time_s, o.settled_time_s);
  EXPECT_GE(o.settled_time_s, o.diagnostics.settling_window_s);
  EXPECT_LT(o.settled_time_s, cap);
  EXPECT_GT(o.diagnostics.settling_checks, 10u);
  EXPECT_EQ(last_state, "settled");
  EXPECT_TRUE(saw_contact || o.diagnostics.settling_checks > 0);
  // A settled 1 m/s contact of porous bodies sticks: one body remains.
  EXPECT_NE(o.classification.broad, BroadClass::unresolved);
  EXPECT_EQ(o.classification.broad, BroadClass::sticking) << o.classification.reason;
  EXPECT_EQ(o.provenance.choices.count("settling"), 1u);
  EXPECT_EQ(o.provenance.choices.count("settling.resolved"), 1u);
  EXPECT_FALSE(o.spec.end_time_s.has_value());
}

TEST(SettledCollision, AnEndTimeTooShortIsUnresolvedWithItsReason) {
  CollisionSpec spec = small_spec();
  // 1 ms: the projectile has moved 1 mm into the target at 1 m/s; the bodies are still
  // approaching each other across the contact.
  spec.end_time_s = 0.001;
  const Outcome o = run_collision(spec, {}, std::stop_token{});
  EXPECT_FALSE(o.settled);
  EXPECT_EQ(o.stop_reason, StopReason::cap_reached);
  EXPECT_EQ(o.not_settled_reason, NotSettledReason::in_contact_compacting);
  EXPECT_EQ(o.classification.broad, BroadClass::unresolved);
  EXPECT_EQ(o.classification.guttler, GuttlerType::unspecified);
  EXPECT_NE(o.classification.reason.find("still in contact and approaching"), std::string::npos)
      << o.classification.reason;
  EXPECT_NE(o.classification.reason.find("read as STICKING"), std::string::npos)
      << o.classification.reason;
  // Populations are still reported.
  EXPECT_GT(o.largest.mass_kg, 0.0);
  EXPECT_DOUBLE_EQ(o.end_time_cap_s, 0.001);
  EXPECT_NEAR(o.diagnostics.simulated_time_s, 0.001, 1e-12);
}

TEST(SettledCollision, ACancelledRunHasNoOutcome) {
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(run_collision(small_spec(), {}, stop.get_token()), Cancelled);
}

}  // namespace
}  // namespace fourpop
