#pragma once
// The outcome at a spec that was not simulated, from outcomes that were (`fourpop predict`, the
// PredictOutcome call; docs/analysis.md §11). Among the settled outcomes of specs equal to the
// asked one in everything but the velocity, the answer is
//   - exact: an outcome at the same velocity (the latest, where several code versions ran it);
//   - bracketed: between the nearest simulated velocities v_lo < v < v_hi, each quantity of the
//     coagulation table (fourpop/api/coag_columns.hpp) linear in ln v,
//       q(v) = q_lo + (q_hi − q_lo) ln(v/v_lo) / ln(v_hi/v_lo);
//   - extrapolated: beyond the simulated velocities but within max_log_velocity_distance in
//     ln v of the nearest, that outcome's values (no trend is extended past the data);
//   - out of reach: no such outcome, or none near enough; the reason says which.
// Pure functions of the outcomes given: the daemon passes the catalogue's candidates, the CLI
// an exported JSONL file.
#include <span>
#include <string>

#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/v1/service.pb.h"

namespace fourpop::api {

inline constexpr double kDefaultMaxLogVelocityDistance = 0.18232155679395462;  // ln 1.2

// The identity of a spec but for its velocity: its canonical form (canonical_spec_json) with
// v0 = 0, no end-time cap (it scales with v0) and the thread count unset. Outcomes whose specs
// share it differ only in velocity.
std::string spec_identity_without_velocity(CollisionSpec spec);

// The answer for `spec` from `outcomes` (any: the unsettled and those of other specs are
// skipped). Throws SpecError("max_log_velocity_distance") outside [0, 1].
v1::PredictOutcomeResponse predict_outcome(
    const CollisionSpec& spec, std::span<const v1::Outcome> outcomes,
    double max_log_velocity_distance = kDefaultMaxLogVelocityDistance);

}  // namespace fourpop::api
