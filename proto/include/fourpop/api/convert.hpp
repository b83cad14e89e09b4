#pragma once
// The mapping between the v1 protobuf API and the core's plain C++ types (docs/design.md §2: the
// core never sees protobuf). Shared by the daemon's gRPC adapter and `fourpop run`.
#include <string>

#include "fourpop/analysis/outcome.hpp"
#include "fourpop/run_result.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/v1/collision.pb.h"
#include "fourpop/v1/service.pb.h"

namespace fourpop::api {

// Unset optional numerics take the core's defaults; an unset material preset is the default
// preset. Does not validate ranges (validate_spec does); throws SpecError for an unknown kernel.
CollisionSpec from_proto(const v1::CollisionSpec& message);
v1::CollisionSpec to_proto(const CollisionSpec& spec);  // every numerics field set (resolved)

v1::Outcome to_proto(const Outcome& outcome);

// A run's progress as the API shows it, for `fourpop run` and the daemon alike: fraction =
// simulated / end time, clamped to [0, 1] (0 while the end time is unknown), an unknown ETA as 0.
v1::Progress to_proto(const SimulationProgress& progress);

// The spec-file format: protobuf JSON of fourpop.v1.CollisionSpec. Strict JSON first
// (check_strict_json: no trailing comma, no duplicate key, finite numbers; SpecError naming the
// key path, line and column), then SpecError("spec", ...) with protobuf's message for an unknown
// field or a value of the wrong type.
v1::CollisionSpec spec_from_json(const std::string& json);

// Protobuf JSON with snake_case field names (docs/design.md §6); `pretty` adds indentation.
std::string to_json(const google::protobuf::Message& message, bool pretty = true);

// The canonical form of a spec, the identity of a run: every default resolved (numerics and the
// material preset expanded into all its parameters), fields in a fixed order, no whitespace.
// Two specs describe the same run exactly when their canonical forms (and code versions) match.
std::string canonical_spec_json(const CollisionSpec& spec);

}  // namespace fourpop::api
