#include "snapshot_schedule.hpp"

#include <algorithm>

#include "fourpop/io/snapshot.hpp"

namespace fourpop {

SnapshotSchedule::SnapshotSchedule(const SnapshotOptions& options, double end_time_s)
    : options_(options), end_(end_time_s) {}

double SnapshotSchedule::snapshot_time(std::uint32_t k) const {
  return options_.count <= 1 ? end_ : end_ * double(k) / double(options_.count - 1);
}

double SnapshotSchedule::step_limit(double time, double max_dt) const {
  if (next_ < options_.count) max_dt = std::min(max_dt, std::max(snapshot_time(next_) - time, 0.0));
  return max_dt;
}

void SnapshotSchedule::write_due(double time, const ParticleSet& particles,
                                 const MaterialParameters& material, bool final_state) {
  while (next_ < options_.count && (final_state || time >= snapshot_time(next_) * (1 - 1e-12))) {
    write_snapshot(options_.directory, next_, time, particles, material);
    ++next_;
  }
}

void SnapshotSchedule::save_state(StateWriter& w) const {
  w.tag("SNAP");
  w.u32(next_);
}

void SnapshotSchedule::restore_state(StateReader& r) {
  r.expect_tag("SNAP");
  next_ = r.u32();
  if (next_ > options_.count)
    throw CheckpointError("snapshot " + std::to_string(next_) + " is next, of " +
                          std::to_string(options_.count));
}

}  // namespace fourpop
