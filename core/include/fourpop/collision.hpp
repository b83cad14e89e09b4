#pragma once
// One collision, end to end: simulate (fourpop/simulation.hpp), then analyse the final state into
// the four-population outcome (analysis/). This is what the daemon's workers and `fourpop run`
// call.
#include <stop_token>

#include "fourpop/analysis/outcome.hpp"
#include "fourpop/io/snapshot.hpp"
#include "fourpop/simulation.hpp"

namespace fourpop {

// Throws SpecError (invalid spec, before anything is allocated), Cancelled, SimulationError, or
// InvariantViolation (a bug in the analysis: the outcome is never returned); with checkpoints
// (simulate()) also Checkpointed. The checkpoint file is left for the caller to remove.
Outcome run_collision(const CollisionSpec& spec, const ProgressCallback& progress,
                      std::stop_token stop, const CheckpointOptions& checkpoints = {});

// The four populations of a snapshot a run wrote (`fourpop run --snapshots`), analysed again with
// other analysis choices (numerics.linking_length_factor). `initial` is the same run's snapshot at
// t = 0: the initial state, the bodies and the centre-of-mass frame. Particles missing from
// `state` are counted as removed, with their initial state (a snapshot does not keep removed
// particles). No settling judgement: the class is that of the state as it stands. Throws
// std::invalid_argument when `state` holds particles that `initial` does not.
Outcome analyse_snapshot(const Snapshot& initial, const Snapshot& state, const Numerics& numerics);

}  // namespace fourpop
