#pragma once
// The SQLite catalogue of fourpopd: specs, jobs, outcomes, fragments, events, provenance.
// One class, its members in one source file per role (docs/design.md §4): catalogue.cpp (opening,
// connections), jobs.cpp (submission and queue transitions), outcomes.cpp (the outcomes table
// from the outcome column table, recording a success), queries.cpp (the column whitelist and
// pagination), integrity.cpp (the integrity checks); schema.cpp holds the versions.
//
// Concurrency: every write goes through one writer connection guarded by a mutex, each in a
// BEGIN IMMEDIATE transaction, so a job's outcome, fragments, provenance, state and event land
// together or not at all. Reads use their own connections (a small pool) in WAL mode and so only
// ever see committed transactions; they never wait for the writer.
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "catalogue/sqlite.hpp"
#include "fourpop/v1/collision.pb.h"
#include "job/job.hpp"

namespace fourpop::catalogue {

using server::Job;
using server::JobEvent;
using server::JobProgress;
using server::JobState;

struct NewJob {
  std::string id;
  CollisionSpec spec;
  std::string
      canonical_spec;     // api::canonical_spec_json(spec): the run's identity with code_version
  std::string spec_json;  // protobuf JSON of the spec, to rebuild it
  int priority = 0;
  double end_time_s = 0;  // the spec's end time, or the automatic cap it resolves to, s
};

struct SweepRecord {
  std::string id;
  std::string base_spec_json;
  std::string grid_json;
};

struct Submitted {
  Job job;
  bool duplicate =
      false;  // an identical run (spec + code version) was already queued, running or done
};

struct ListJobsQuery {
  std::vector<JobState> states;  // empty = all
  std::string sweep_id;          // empty = any
  std::uint32_t page_size = 50;  // 0 = default; at most 1000
  std::string page_token;
};

struct ListJobsResult {
  std::vector<Job> jobs;
  std::string next_page_token;
};

struct RangeCondition {
  std::string field;  // a whitelisted column (filterable_fields())
  std::optional<double> min, max;
};

// Caps on one query's conditions (Catalogue::query refuses more with InvalidArgument naming the
// field and the cap): range filters, and names in each of broad, guttler and states.
inline constexpr std::size_t kMaxQueryFilters = 64;
inline constexpr std::size_t kMaxQueryNames = 64;

struct CatalogueQuery {
  std::vector<RangeCondition> ranges;
  std::vector<std::string> broad;    // proto enum names ("FRAGMENTATION"); empty = any
  std::vector<std::string> guttler;  // proto enum names ("S4"); empty = any
  std::vector<JobState> states;      // empty = SUCCEEDED
  std::string order_by;  // a whitelisted column (sortable_fields()), empty = submission order
  bool descending = false;
  std::uint32_t page_size = 50;
  std::string page_token;
};

struct CatalogueEntry {
  Job job;
  std::string outcome_json;  // empty unless the job SUCCEEDED
};

struct CatalogueResult {
  std::vector<CatalogueEntry> entries;
  std::string next_page_token;
  std::uint64_t total = 0;
};

struct IntegrityReport {
  std::vector<std::string> problems;  // empty = all checks passed
  bool ok() const { return problems.empty(); }
};

// The Slurm batch job of a job (table slurm_batches, schema version 4; job/slurm_executor.hpp).
struct SlurmBatch {
  std::string slurm_job_id;       // the latest submission's id, as sbatch printed it
  std::uint32_t submissions = 0;  // how often the job went to sbatch, all attempts together
  bool followed = false;  // the batch job is still to be followed (not yet ended and taken in)
};

struct CatalogueOptions {
  int busy_timeout_ms = 10'000;
};

// Fields a RangeFilter may name and columns a query may sort by (the whitelist; anything else is
// refused with InvalidArgument before any SQL is built).
std::vector<std::string> filterable_fields();
std::vector<std::string> sortable_fields();

class Catalogue {
 public:
  // Opens or creates the database file and migrates it to kSchemaVersion.
  explicit Catalogue(const std::string& path, CatalogueOptions options = {});
  ~Catalogue();
  Catalogue(const Catalogue&) = delete;
  Catalogue& operator=(const Catalogue&) = delete;

  const std::string& path() const { return path_; }

  // --- writes (one writer, BEGIN IMMEDIATE each) ---

  // Writes all new jobs or none. A job whose canonical spec and code version match a job that is
  // QUEUED, RUNNING or SUCCEEDED is not written: that job is returned with duplicate = true. A
  // FAILED or CANCELLED match does not count: a new job is written (the old one stays as history).
  // Throws ResourceExhausted when the new QUEUED jobs would exceed max_queued.
  std::vector<Submitted> submit(const std::vector<NewJob>& jobs, const std::string& code_version,
                                std::uint64_t max_queued,
                                const std::optional<SweepRecord>& sweep = std::nullopt);

  // The QUEUED job of highest priority (then earliest submission) becomes RUNNING.
  std::optional<Job> claim_next();
  void record_progress(const std::string& job_id, const JobProgress& progress);
  // RUNNING -> SUCCEEDED with the outcome, its fragments and provenance, in one transaction.
  // Throws FailedPrecondition (and writes nothing) when the job is not RUNNING.
  void record_success(const std::string& job_id, const v1::Outcome& outcome);
  void record_failure(const std::string& job_id, const std::string& error);  // RUNNING -> FAILED
  // RUNNING or QUEUED -> CANCELLED; returns false when the job was in neither state.
  bool record_cancelled(const std::string& job_id, const std::string& reason);
  void requeue(const std::string& job_id, const std::string& reason);  // RUNNING -> QUEUED
  // An event of a RUNNING job that changes no state (RUNNING -> RUNNING): what happened to its
  // run, e.g. that it resumed from its checkpoint or why the checkpoint was refused. Nothing is
  // written when the job is not RUNNING.
  void record_note(const std::string& job_id, const std::string& reason);
  // Every RUNNING job -> QUEUED (a daemon start after a crash or stop); returns how many.
  int requeue_running(const std::string& reason);

  // --- Slurm batch jobs (slurm_batches.cpp) ---

  // A RUNNING job went to sbatch as `slurm_job_id`: stored as followed, submissions + 1, with
  // the job's RUNNING -> RUNNING event "<how> batch job <id> (submission <n>)", in one
  // transaction. Throws FailedPrecondition (and writes nothing) when the job is not RUNNING.
  void record_slurm_submission(const std::string& job_id, const std::string& slurm_job_id,
                               const std::string& how = "submitted to Slurm as");
  // The job's batch job has ended and was taken in (or is lost): no longer followed.
  void release_slurm_batch(const std::string& job_id);
  std::optional<SlurmBatch> slurm_batch(const std::string& job_id);

  // --- reads (own connections, one snapshot per call) ---

  Job get_job(const std::string& job_id);  // throws NotFound
  std::optional<Job> find_job(const std::string& job_id);
  std::vector<JobEvent> events(const std::string& job_id);
  std::string outcome_json(const std::string& job_id);  // throws NotFound when there is none
  ListJobsResult list_jobs(const ListJobsQuery& query);
  CatalogueResult query(const CatalogueQuery& query);
  std::uint64_t count_jobs(JobState state);

  // PRAGMA integrity_check, foreign_key_check and the catalogue's own invariants: every
  // SUCCEEDED job has exactly one outcome (and provenance), no other job has one, every job's
  // last event is a transition into its current state.
  IntegrityReport check_integrity();

 private:
  // A pooled read-only connection, returned to the pool when the call is done with it.
  class ReaderLease {
   public:
    explicit ReaderLease(Catalogue& catalogue)
        : catalogue_(catalogue), connection_(catalogue.acquire_reader()) {}
    ~ReaderLease() { catalogue_.release_reader(std::move(connection_)); }
    ReaderLease(const ReaderLease&) = delete;
    ReaderLease& operator=(const ReaderLease&) = delete;
    Connection& operator*() { return *connection_; }
    Connection* operator->() { return connection_.get(); }

   private:
    Catalogue& catalogue_;
    std::unique_ptr<Connection> connection_;
  };
  std::unique_ptr<Connection> acquire_reader();
  void release_reader(std::unique_ptr<Connection> connection);
  void insert_event(const std::string& job_id, std::optional<JobState> from, JobState to,
                    const std::string& reason, const std::string& at);

  std::string path_;
  CatalogueOptions options_;
  std::mutex writer_mutex_;
  std::unique_ptr<Connection> writer_;
  std::mutex readers_mutex_;
  std::vector<std::unique_ptr<Connection>> idle_readers_;
};

}  // namespace fourpop::catalogue
