// fourpop predict's answer (fourpop/api/predict.hpp): a simulated spec returns its stored outcome
// exactly; a quantity linear in ln v is interpolated exactly between the bracketing velocities
// of otherwise equal specs; past the simulated range the nearest outcome answers within the
// reach and nothing beyond it; other specs, unsettled outcomes and a bad reach are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fourpop/api/convert.hpp"
#include "fourpop/api/predict.hpp"
#include "fourpop/error.hpp"

namespace fourpop {
namespace {

CollisionSpec spec_at(double velocity, double target_filling_factor = 0.35) {
  CollisionSpec s;
  s.target = {0.10, target_filling_factor, {0, 0, 0}};
  s.projectile = {0.06, 0.35, {0, 0, 0}};
  s.velocity_mps = velocity;
  s.lattice_spacing_m = 0.0078;
  return s;
}

// An outcome whose largest fragment's mass fraction is 0.9 − 0.1 ln v and whose power law
// carries the rest (a dependence linear in ln v, which interpolation must reproduce exactly).
v1::Outcome outcome_at(double velocity, const std::string& id, bool settled = true) {
  v1::Outcome o;
  o.set_job_id(id);
  *o.mutable_spec() = api::to_proto(spec_at(velocity));
  o.mutable_initial()->set_target_mass_kg(3.0);
  o.mutable_initial()->set_projectile_mass_kg(1.0);
  const double fraction = 0.9 - 0.1 * std::log(velocity);
  o.mutable_largest()->set_mass_kg(4.0 * fraction);
  o.mutable_largest()->set_filling_factor_mean(0.35 + 0.01 * std::log(velocity));
  o.mutable_power_law()->set_mass_kg(4.0 * (1 - fraction));
  o.mutable_power_law()->set_filling_factor_mean(0.44);
  o.mutable_power_law_fit()->set_valid(true);
  o.mutable_power_law_fit()->set_kappa(0.5 + 0.25 * std::log(velocity));
  o.mutable_power_law_fit()->set_mu_pw(0.3);
  o.mutable_classification()->set_broad(velocity < 3 ? v1::STICKING : v1::FRAGMENTATION);
  o.set_settled(settled);
  return o;
}

double quantity(const v1::PredictOutcomeResponse& p, const std::string& name) {
  for (const auto& q : p.predicted())
    if (q.name() == name) return q.value();
  ADD_FAILURE() << "no predicted " << name;
  return NAN;
}

bool has_quantity(const v1::PredictOutcomeResponse& p, const std::string& name) {
  for (const auto& q : p.predicted())
    if (q.name() == name) return true;
  return false;
}

const std::vector<v1::Outcome> kCatalogue = {outcome_at(4.0, "four"), outcome_at(1.0, "one"),
                                             outcome_at(2.0, "two"),
                                             outcome_at(1.5, "unsettled", false)};

TEST(Predict, ASimulatedSpecReturnsItsStoredOutcomeExactly) {
  const auto p = api::predict_outcome(spec_at(2.0), kCatalogue);
  EXPECT_EQ(p.reach(), v1::PREDICTION_EXACT);
  ASSERT_EQ(p.nearest_size(), 1);
  EXPECT_EQ(p.nearest(0).job_id(), "two");
  EXPECT_EQ(p.log_velocity_distance(), 0.0);
  EXPECT_EQ(quantity(p, "largest_mass_fraction"), kCatalogue[2].largest().mass_kg() / 4.0);
  EXPECT_EQ(quantity(p, "power_law_kappa"), kCatalogue[2].power_law_fit().kappa());
  EXPECT_FALSE(has_quantity(p, "second_filling_factor")) << "no second fragment, no φ2";
}

TEST(Predict, ALinearDependenceInLogVelocityIsInterpolatedExactly) {
  for (double v : {1.2, std::sqrt(2.0), 1.9, 3.0}) {
    const auto p = api::predict_outcome(spec_at(v), kCatalogue);
    EXPECT_EQ(p.reach(), v1::PREDICTION_BRACKETED) << v;
    ASSERT_EQ(p.nearest_size(), 2);
    EXPECT_LT(p.nearest(0).spec().velocity_mps(), v);
    EXPECT_GT(p.nearest(1).spec().velocity_mps(), v);
    // Linear in ln v at both ends, so exact to round-off (a few ulps of terms of order 1).
    EXPECT_NEAR(quantity(p, "largest_mass_fraction"), 0.9 - 0.1 * std::log(v), 1e-14) << v;
    EXPECT_NEAR(quantity(p, "power_law_kappa"), 0.5 + 0.25 * std::log(v), 1e-14) << v;
    EXPECT_NEAR(quantity(p, "largest_filling_factor"), 0.35 + 0.01 * std::log(v), 1e-15) << v;
    const double nearest = std::min(std::log(v / p.nearest(0).spec().velocity_mps()),
                                    std::log(p.nearest(1).spec().velocity_mps() / v));
    EXPECT_NEAR(p.log_velocity_distance(), nearest, 1e-15);
  }
  // The unsettled 1.5 m/s outcome is not a bracket.
  EXPECT_EQ(api::predict_outcome(spec_at(1.4), kCatalogue).nearest(1).job_id(), "two");
  // Between a sticking and a fragmenting point the answer says a transition lies there.
  EXPECT_NE(api::predict_outcome(spec_at(3.0), kCatalogue).reason().find("transition"),
            std::string::npos);
}

TEST(Predict, BeyondTheSimulatedVelocitiesTheNearestAnswersWithinTheReachOnly) {
  const auto near = api::predict_outcome(spec_at(4.5), kCatalogue);  // ln(4.5/4) = 0.118
  EXPECT_EQ(near.reach(), v1::PREDICTION_EXTRAPOLATED);
  EXPECT_NEAR(near.log_velocity_distance(), std::log(4.5 / 4.0), 1e-15);
  EXPECT_EQ(quantity(near, "largest_mass_fraction"), kCatalogue[0].largest().mass_kg() / 4.0);
  const auto far = api::predict_outcome(spec_at(6.0), kCatalogue);  // ln 1.5 = 0.405
  EXPECT_EQ(far.reach(), v1::PREDICTION_OUT_OF_REACH);
  EXPECT_EQ(far.predicted_size(), 0);
  EXPECT_NE(far.reason().find("beyond the reach"), std::string::npos) << far.reason();
  EXPECT_EQ(api::predict_outcome(spec_at(6.0), kCatalogue, 0.5).reach(),
            v1::PREDICTION_EXTRAPOLATED);
  EXPECT_EQ(api::predict_outcome(spec_at(0.9), kCatalogue).reach(), v1::PREDICTION_EXTRAPOLATED);
}

TEST(Predict, OtherSpecsAndABadReachAreRefusedWithAReason) {
  const auto other = api::predict_outcome(spec_at(2.0, 0.40), kCatalogue);
  EXPECT_EQ(other.reach(), v1::PREDICTION_OUT_OF_REACH);
  EXPECT_EQ(other.nearest_size(), 0);
  EXPECT_NE(other.reason().find("equal to this one but for its velocity"), std::string::npos);
  CollisionSpec numerics = spec_at(2.0);
  numerics.numerics.viscosity_alpha = 0.5;
  EXPECT_EQ(api::predict_outcome(numerics, kCatalogue).reach(), v1::PREDICTION_OUT_OF_REACH);
  // The thread count and the end-time cap are not part of the identity.
  CollisionSpec threads = spec_at(2.0);
  threads.numerics.threads = 2;
  threads.end_time_s = 0.5;
  EXPECT_EQ(api::predict_outcome(threads, kCatalogue).reach(), v1::PREDICTION_EXACT);
  try {
    api::predict_outcome(spec_at(2.0), kCatalogue, 1.5);
    FAIL() << "a reach of 1.5 was accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "max_log_velocity_distance");
  }
}

}  // namespace
}  // namespace fourpop
