#pragma once
// One collision, end to end: simulate (sph/simulation.hpp), then analyse the final state into the
// four-population outcome (analysis/). This is what the daemon's workers and `fourpop run` call.
#include <stop_token>

#include "fourpop/analysis/outcome.hpp"
#include "fourpop/sph/simulation.hpp"

namespace fourpop {

// Throws SpecError (invalid spec, before anything is allocated), Cancelled, SimulationError, or
// InvariantViolation (a bug in the analysis: the outcome is never returned).
Outcome run_collision(const CollisionSpec& spec, const ProgressCallback& progress,
                      std::stop_token stop);

}  // namespace fourpop
