#pragma once
// The job model of fourpopd (docs/design.md §6): a collision spec waiting for, running in, or
// finished by a worker. States: QUEUED -> RUNNING -> SUCCEEDED | FAILED | CANCELLED, and RUNNING ->
// QUEUED when the daemon stops (or restarts after a crash) while the job runs.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/simulation.hpp"

namespace fourpop::server {

enum class JobState { queued, running, succeeded, failed, cancelled };

const char* job_state_name(JobState state);  // "QUEUED", ... as in the proto enum
std::optional<JobState> job_state_from_name(std::string_view name);
inline bool is_finished(JobState state) {
  return state == JobState::succeeded || state == JobState::failed || state == JobState::cancelled;
}

// A running job's progress: the core's own record (the newest the run reported).
using JobProgress = SimulationProgress;

struct Job {
  std::string id;
  JobState state = JobState::queued;
  CollisionSpec spec;
  int priority = 0;
  std::string sweep_id;                             // the sweep that created it, empty if none
  std::string created_at, started_at, finished_at;  // RFC 3339 UTC, empty when not yet
  std::string error;
  JobProgress progress;
  double end_time_s = 0;  // the end time resolved at submission (the automatic cap if unset), s
  std::uint32_t attempts = 0;
  std::string code_version;
};

// A transition of a job, as recorded in the events table.
struct JobEvent {
  std::string at;
  std::optional<JobState> from;
  JobState to = JobState::queued;
  std::string reason;
};

// Domain errors the gRPC adapter maps onto status codes (docs/design.md §7).
class NotFound : public std::runtime_error {  // -> NOT_FOUND
 public:
  using std::runtime_error::runtime_error;
};
class ResourceExhausted : public std::runtime_error {  // -> RESOURCE_EXHAUSTED
 public:
  using std::runtime_error::runtime_error;
};
class FailedPrecondition : public std::runtime_error {  // -> FAILED_PRECONDITION
 public:
  using std::runtime_error::runtime_error;
};
// The catalogue could not be read or written (the storage layer's own errors derive from this):
// -> UNAVAILABLE when `busy` (another writer held it past the busy timeout: retry), else INTERNAL.
class StorageError : public std::runtime_error {
 public:
  StorageError(const std::string& message, bool busy) : std::runtime_error(message), busy_(busy) {}
  bool busy() const noexcept { return busy_; }

 private:
  bool busy_;
};
// A request argument that is not a spec field (filter field, page token): -> INVALID_ARGUMENT.
class InvalidArgument : public std::invalid_argument {
 public:
  InvalidArgument(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

// Current time as RFC 3339 UTC with milliseconds ("2026-12-13T19:45:00.123Z").
std::string utc_now();

}  // namespace fourpop::server
