#pragma once
// The job service of fourpopd: submission (validation, caps, dedup, sweeps), the worker pool that
// hands queued jobs to the executor (job/job_executor.hpp: local runs through the core, or Slurm
// batch jobs), cancellation, and change notification for watchers. Plain C++ over the catalogue:
// the gRPC adapter is a thin layer on top.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "catalogue/catalogue.hpp"
#include "fourpop/analysis/outcome.hpp"
#include "fourpop/simulation.hpp"
#include "fourpop/version.hpp"
#include "job/job.hpp"
#include "job/job_executor.hpp"

namespace fourpop::server {

// What a worker calls to run one collision: run_collision in production, a stand-in in tests of
// the queue. Must throw fourpop::Cancelled soon after `stop` is requested (or
// fourpop::Checkpointed, when the checkpoint options asked for one on stopping).
using CollisionRunner = std::function<Outcome(const CollisionSpec&, const ProgressCallback&,
                                              std::stop_token, const CheckpointOptions&)>;

struct JobServiceOptions {
  // Jobs run at once: local runs, or Slurm batch jobs followed at once (each worker thread
  // follows one; docs/deploy.md, "Running the jobs on a Slurm cluster").
  unsigned workers = 1;
  unsigned threads_per_job =
      1;  // numerics.threads of a job whose spec does not set it (0 = all cores)
  std::uint64_t max_particles = kMaxParticlesPerRun;  // per job; more is RESOURCE_EXHAUSTED
  std::uint64_t max_queued = 10'000;                  // QUEUED jobs; more is RESOURCE_EXHAUSTED
  std::string code_version = fourpop::code_version();
  std::chrono::milliseconds progress_interval{
      1000};  // at most one progress write per job per interval
  // A job's end (outcome, failure, cancel, requeue) the catalogue refuses (a full disk, a lock
  // held elsewhere) is tried this many times, waiting storage_retry_delay after the first
  // refusal and twice as long after each next one (at most 8 s); docs/service.md, "Storage
  // failures".
  unsigned storage_attempts = 6;
  std::chrono::milliseconds storage_retry_delay{250};
  // Snapshot output goes under <data_dir>/snapshots/<job id>/<spec's snapshots.directory>; with
  // no data_dir a spec asking for snapshots is refused (a client never picks a server path).
  std::string data_dir;
  // Checkpoints of running jobs (docs/deploy.md, "Checkpoints"; job/job_checkpoint.hpp):
  // <data_dir>/checkpoints/<job id>.ckpt, written every checkpoint_interval_s of wall time and when
  // the daemon stops, so a job requeued by a stop, a crash or a kill resumes from it; removed when
  // the job ends. None when 0 or without a data_dir.
  double checkpoint_interval_s = 600;
};

// A spec as submitted: whether it named its own thread count decides if threads_per_job applies.
struct SubmittedSpec {
  CollisionSpec spec;
  bool threads_set = false;
};

// The axes of a sweep (fourpop.v1.SweepGrid): every combination of the non-empty lists.
struct SweepAxes {
  std::vector<double> velocity_mps;
  std::vector<double> target_radius_m;
  std::vector<double> projectile_radius_m;
  std::vector<double> target_filling_factor;
  std::vector<double> projectile_filling_factor;
  std::vector<double> impact_parameter_m;
};

// One axis of a sweep: the grid's list (`grid_field`, as in fourpop.v1.SweepGrid) and the spec
// field it sets (`spec_field`, as in messages).
struct SweepAxis {
  const char* grid_field;
  const char* spec_field;
  std::vector<double> SweepAxes::*values;
  double& (*field)(CollisionSpec& spec);
};

// The axes in grid order: the first varies slowest.
inline constexpr SweepAxis kSweepAxes[] = {
    {"velocity_mps", "velocity_mps", &SweepAxes::velocity_mps,
     [](CollisionSpec& s) -> double& { return s.velocity_mps; }},
    {"target_radius_m", "target.radius_m", &SweepAxes::target_radius_m,
     [](CollisionSpec& s) -> double& { return s.target.radius_m; }},
    {"projectile_radius_m", "projectile.radius_m", &SweepAxes::projectile_radius_m,
     [](CollisionSpec& s) -> double& { return s.projectile.radius_m; }},
    {"target_filling_factor", "target.filling_factor", &SweepAxes::target_filling_factor,
     [](CollisionSpec& s) -> double& { return s.target.filling_factor; }},
    {"projectile_filling_factor", "projectile.filling_factor",
     &SweepAxes::projectile_filling_factor,
     [](CollisionSpec& s) -> double& { return s.projectile.filling_factor; }},
    {"impact_parameter_m", "impact_parameter_m", &SweepAxes::impact_parameter_m,
     [](CollisionSpec& s) -> double& { return s.impact_parameter_m; }},
};

struct SweepResult {
  std::string sweep_id;
  std::vector<catalogue::Submitted> jobs;  // one per distinct grid point, in grid order
};

// The cartesian product of the axes over the base spec, in kSweepAxes order (velocity slowest).
std::vector<CollisionSpec> expand_sweep(const CollisionSpec& base, const SweepAxes& axes);
std::uint64_t sweep_size(const SweepAxes& axes);

// The catalogue's record of a resolved spec: its canonical form, its JSON and its end time, which
// is resolved here, once (the spec's, or the core's automatic cap: analysis/settling.hpp).
catalogue::NewJob new_job_record(std::string id, const CollisionSpec& spec, int priority);

class JobService {
 public:
  // The local executor over `runner` (job/local_executor.hpp), checkpoints as `options` say.
  JobService(catalogue::Catalogue& catalogue, CollisionRunner runner, JobServiceOptions options);
  JobService(catalogue::Catalogue& catalogue, std::unique_ptr<JobExecutor> executor,
             JobServiceOptions options);
  ~JobService();
  JobService(const JobService&) = delete;
  JobService& operator=(const JobService&) = delete;

  // Requeues jobs a previous daemon left RUNNING, then starts the workers.
  void start();
  // Stops the workers: running jobs are interrupted and go back to QUEUED (not CANCELLED), so the
  // next start runs them again. Idempotent.
  void stop();

  // Validates (SpecError naming the field and range; ResourceExhausted for the particle cap and
  // the queue cap) and writes the job before returning. An identical run already QUEUED, RUNNING
  // or SUCCEEDED is returned instead, with duplicate = true.
  catalogue::Submitted submit(const SubmittedSpec& submitted, int priority);
  // Validates every grid point before writing any; all points are written or none.
  SweepResult submit_sweep(const SubmittedSpec& base, const SweepAxes& axes, int priority,
                           const std::string& grid_json);

  // A QUEUED job is CANCELLED at once. A RUNNING job is told to stop and CANCELLED when its run
  // returns (within about a second); this waits up to `wait` for that. Cancelling a CANCELLED
  // job returns it; a SUCCEEDED or FAILED one is FailedPrecondition; unknown is NotFound.
  Job cancel(const std::string& job_id, std::chrono::milliseconds wait = std::chrono::seconds(5));

  // The job as the catalogue has it, except a job whose end could not be stored yet: that one is
  // shown in its final state (with the reason, and that it is not yet in the catalogue).
  Job get(const std::string& job_id);
  catalogue::Catalogue& catalogue() { return catalogue_; }
  const JobServiceOptions& options() const { return options_; }
  const JobExecutor& executor() const { return *executor_; }

  // Change notification for watchers: a counter that grows with every state transition and
  // stored progress. wait_for_change returns the counter once it differs from `seen`, after
  // `timeout`, or at once when the service is stopping.
  std::uint64_t change_count();
  std::uint64_t wait_for_change(std::uint64_t seen, std::chrono::milliseconds timeout);
  bool stopping();

 private:
  struct RunningJob {
    std::stop_source stop;
    bool cancel_requested = false;  // by a user (else a stop is the daemon stopping)
  };

  // The end of a run that every storage attempt failed to record: kept here and written as
  // soon as the catalogue takes it (retry_unstored, once a second); a restart before that finds
  // the job RUNNING and requeues it.
  struct UnstoredEnd {
    JobState state;      // FAILED or CANCELLED
    std::string reason;  // the error of a FAILED job, the event reason of a CANCELLED one
  };

  void worker_loop(unsigned index);
  // Runs `write` until it succeeds, storage_attempts times at most with backoff (cut short when
  // the service stops); nullopt once stored, else the last error. FailedPrecondition passes.
  std::optional<std::string> store_end(const std::string& job_id, const char* what,
                                       const std::function<void()>& write);
  void record_end_or_keep(const std::string& job_id, UnstoredEnd end);
  void retry_unstored();
  void run_job(const Job& job, std::stop_source stop);
  // A run that stopped (Cancelled, Checkpointed): CANCELLED when a user asked, else back to
  // QUEUED with the reason and `checkpoint_note` ("; checkpoint at step N ...", or empty).
  // A run lost from outside (RunLost) goes back to QUEUED with `lost` as the reason.
  void end_interrupted(const std::string& id, bool cancel_requested,
                       const std::string& checkpoint_note, const std::string& lost = {});
  void notify_change();
  CollisionSpec resolve(const SubmittedSpec& submitted, const std::string& job_id);
  void check_limits(const CollisionSpec& spec, const std::string& where);
  std::string new_id(const char* prefix);

  catalogue::Catalogue& catalogue_;
  std::unique_ptr<JobExecutor> executor_;
  JobServiceOptions options_;

  std::mutex mutex_;  // guards running_, stopping_, started_, and orders claims against cancels
  std::condition_variable work_available_;
  std::map<std::string, RunningJob> running_;
  std::mutex unstored_mutex_;  // guards unstored_ (taken after mutex_ when both are held)
  std::map<std::string, UnstoredEnd> unstored_;
  bool stopping_ = false;
  bool started_ = false;
  std::vector<std::thread> workers_;

  std::mutex change_mutex_;
  std::condition_variable changed_;
  std::uint64_t change_count_ = 0;

  std::mutex id_mutex_;
  std::mt19937_64 id_generator_;
  // Set by stop() before it stops the running jobs: each writes its checkpoint as it stops.
  std::atomic<bool> checkpoint_on_stop_{false};
};

}  // namespace fourpop::server
