#pragma once
// The executor seam of the job service (docs/design.md §5, "Executors"): the worker threads of
// job/job_service.cpp claim a QUEUED job (it becomes RUNNING) and hand it to one executor, which
// runs it to its outcome. `local` (job/local_executor.hpp) runs it in the daemon's process;
// `slurm` (job/slurm_executor.hpp) runs it as a Slurm batch job and follows it there. The job
// service stores what run() returns or throws, the same way for both.
#include <atomic>
#include <functional>
#include <stdexcept>
#include <stop_token>
#include <string>

#include "fourpop/run_result.hpp"
#include "fourpop/v1/collision.pb.h"
#include "job/job.hpp"

namespace fourpop::server {

// What a run gets from the worker that claimed its job.
struct JobRun {
  ProgressCallback progress;  // the newest progress; the job service stores it at its interval
  std::stop_token stop;       // a cancel by a user, or the daemon stopping
  // Whether the stop is a user's cancel (else the daemon is stopping and the job goes back to
  // QUEUED, for this or the next daemon to take up again).
  std::function<bool()> cancel_requested;
  // An event of the RUNNING job that changes no state (Catalogue::record_note); never throws.
  std::function<void(const std::string&)> note;
  const std::atomic<bool>* checkpoint_on_stop = nullptr;  // set when the daemon stops
};

// The run was taken away from outside (a Slurm node failure, a preemption, the batch job killed
// from Slurm's side) and may run again: the job goes back to QUEUED with this message as its
// event's reason. The executor bounds how often (the message says which attempt it was).
class RunLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The job cannot be run by this executor (sbatch refused it, its result in the spool is
// malformed, the attempts are used up): FAILED with this message.
class ExecutorFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class JobExecutor {
 public:
  virtual ~JobExecutor() = default;

  // "local", "slurm": the --executor value.
  virtual const char* name() const = 0;

  // Once, when the job service starts, before any job is claimed (directories, checks).
  virtual void prepare() = 0;

  // Runs the claimed job to its outcome. A job a previous daemon left RUNNING is requeued at
  // start like any other and comes here again: an executor whose runs outlive the daemon takes
  // its run up again rather than starting a second one. After `run.stop` it throws
  // fourpop::Cancelled (or fourpop::Checkpointed) soon; RunLost for a run taken away from outside;
  // ExecutorFailure, SimulationError or SpecError for a run that failed.
  virtual v1::Outcome run(const Job& job, const JobRun& run) = 0;

  // The job has ended and its end is stored (after its run, or cancelled while QUEUED): releases
  // what the executor may still hold for it (a batch job a previous daemon left in Slurm, files
  // in the spool). Never throws.
  virtual void release(const std::string& job_id) = 0;
};

}  // namespace fourpop::server
