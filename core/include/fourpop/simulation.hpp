#pragma once
// The simulation API: run one collision from its spec to its end time.
#include <stop_token>

#include "fourpop/run_result.hpp"
#include "fourpop/scenario/collision_spec.hpp"

namespace fourpop {

// Validates the spec (throws SpecError before allocating), sets up the bodies (docs/model.md §5)
// and integrates until the first settled check after the minimum time (docs/model.md §8) or the cap
// (spec.end_time_s, or default_end_time_cap_s when unset). Throws Cancelled when `stop` is
// requested (within a second) and SimulationError when the step collapses or the state turns
// non-finite.
SimulationResult simulate(const CollisionSpec& spec, const ProgressCallback& progress,
                          std::stop_token stop);

}  // namespace fourpop
