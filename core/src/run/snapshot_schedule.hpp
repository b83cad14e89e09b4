#pragma once
// The run's snapshots (docs/design.md §3): k = 0 .. count−1 at t_k = end·k/(count−1), one
// snapshot at the end when count is 1. The schedule writes each when the run reaches its time and
// shortens the step that would pass it.
#include <cstdint>

#include "fourpop/io/state_stream.hpp"
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

class SnapshotSchedule {
 public:
  SnapshotSchedule(const SnapshotOptions& options, double end_time_s);

  // max_dt, or less so that a step from `time` ends no later than the next snapshot's time
  // (0 when that time has passed).
  double step_limit(double time, double max_dt) const;

  // Writes every snapshot due at `time`; with final_state, every one still left.
  void write_due(double time, const ParticleSet& particles, const MaterialParameters& material,
                 bool final_state);

  // For a checkpoint: the next snapshot's index (the files written so far stay where they are).
  void save_state(StateWriter& w) const;
  void restore_state(StateReader& r);

 private:
  double snapshot_time(std::uint32_t k) const;

  const SnapshotOptions& options_;
  double end_;
  std::uint32_t next_ = 0;
};

}  // namespace fourpop
