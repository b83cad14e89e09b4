#pragma once
// The simulation API: run one collision from its spec to its end time, with checkpoints of its
// whole state if asked (docs/deploy.md, "Checkpoints"; the file: fourpop/io/checkpoint.hpp).
#include <atomic>
#include <cstdint>
#include <functional>
#include <stop_token>
#include <string>

#include "fourpop/run_result.hpp"
#include "fourpop/scenario/collision_spec.hpp"

namespace fourpop {

// What simulate() did with its checkpoint file.
struct CheckpointEvent {
  enum class Kind {
    started,       // no checkpoint at the path: the run starts from step 0
    resumed,       // the run goes on from the checkpoint's step
    refused,       // the file was refused (message: why); the run starts from step 0
    written,       // a checkpoint was written (bytes)
    write_failed,  // a checkpoint could not be written (message: why); the run goes on
  };
  Kind kind = Kind::started;
  std::string message;  // one sentence, with the path
  std::uint64_t step = 0;
  double time_s = 0;
  std::uint64_t bytes = 0;
};
using CheckpointCallback = std::function<void(const CheckpointEvent&)>;

struct CheckpointOptions {
  // Empty: no checkpoints. Otherwise resumed from at the start when it holds a valid checkpoint of
  // this spec and code, and written (atomically, through <path>.tmp) between steps. simulate()
  // leaves the file when it returns: the caller removes it (remove_checkpoint) once the outcome
  // is safe, so a crash between the two only repeats the analysis.
  std::string path;
  // Wall time between checkpoints, s, from the loop's start or the last one; 0 = only when asked.
  double interval_s = 600;
  // Set from any thread (a signal watcher, a shutting-down daemon) to write a checkpoint after
  // the step in progress and stop with Checkpointed. Set before the stop token is requested, it
  // also turns that stop into a checkpoint (Checkpointed rather than Cancelled).
  const std::atomic<bool>* stop_requested = nullptr;
  // Write a checkpoint and stop with Checkpointed once this many steps are done (0 = never): a
  // step budget for a batch slot, and how tests interrupt a run at a chosen step.
  std::uint64_t stop_at_step = 0;
  CheckpointCallback on_event;  // may be empty; called on the simulating thread
};

// Validates the spec (throws SpecError before allocating), sets up the bodies (docs/model.md §5)
// and integrates until the first settled check after the minimum time (docs/model.md §8) or the cap
// (spec.end_time_s, or default_end_time_cap_s when unset). Throws Cancelled when `stop` is
// requested (within a second) and SimulationError when the step collapses or the state turns
// non-finite. With checkpoints it resumes from a valid one, and throws Checkpointed after writing
// the one it was asked to stop with (Cancelled when that write failed). A run interrupted and
// resumed returns the same result, bit for bit, as one that was not (wall times apart).
SimulationResult simulate(const CollisionSpec& spec, const ProgressCallback& progress,
                          std::stop_token stop, const CheckpointOptions& checkpoints = {});

}  // namespace fourpop
