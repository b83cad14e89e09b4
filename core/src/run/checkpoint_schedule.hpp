#pragma once
// The run's checkpoints (docs/deploy.md, "Checkpoints"; CheckpointOptions in
// fourpop/simulation.hpp, the file in fourpop/io/checkpoint.hpp): at the start, the checkpoint to
// resume from when the path holds a valid one; then one every interval of wall time, one when a
// stop is asked and one at the step budget, each between two accepted steps; and the events
// that say what happened to the caller.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fourpop/io/checkpoint.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/simulation.hpp"

namespace fourpop {

class CheckpointSchedule {
 public:
  using Clock = std::chrono::steady_clock;

  CheckpointSchedule(const CheckpointOptions& options, const CollisionSpec& spec);

  bool enabled() const noexcept { return !options_.path.empty(); }
  const std::string& path() const noexcept { return options_.path; }

  // The checked checkpoint at the path, or none: no file (event `started`) or a refused one
  // (event `refused`, with the reason).
  std::optional<Checkpoint> load() const;
  // After its state was restored: event `resumed`.
  void resumed(const CheckpointInfo& info) const;
  // A checkpoint whose state did not fit this run (after its checks passed): event `refused`.
  void refused(const std::string& why) const;

  // The step loop starts: the interval counts from here.
  void start(Clock::time_point now) { last_ = now; }
  // After an accepted step: a checkpoint is due (the interval has passed, a stop was asked, or
  // the step budget is reached).
  bool due(Clock::time_point now, std::uint64_t steps) const;
  // The run stops after this checkpoint (a stop was asked or the budget is reached).
  bool stopping(std::uint64_t steps) const;
  // Writes one (event `written`) and returns true; false when it could not (event
  // `write_failed`, with the reason).
  bool write(std::uint64_t particles, std::uint64_t step, double time_s, std::string_view payload,
             Clock::time_point now);

 private:
  void report(CheckpointEvent::Kind kind, std::string message, std::uint64_t step = 0,
              double time_s = 0, std::uint64_t bytes = 0) const;

  const CheckpointOptions& options_;
  std::string identity_;  // checkpoint_spec_identity of the run's spec
  Clock::time_point last_{};
};

}  // namespace fourpop
