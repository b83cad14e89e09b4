#pragma once
// fourpopd's view of the Slurm queue (job/slurm_executor.hpp): sbatch, squeue (and sacct once
// squeue has forgotten a job), scancel, run as commands (job/command.hpp) and read by the pure
// parsers of job/slurm_state.hpp. One squeue call per poll interval answers every worker: the
// first to ask after the interval asks Slurm about all followed batch jobs at once.
#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "job/slurm_state.hpp"

namespace fourpop::server {

// Slurm did not answer (slurmctld down or unreachable, a command timed out): try again later;
// nothing about the job is known or lost.
class SlurmUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// sbatch refused the job for good (an unknown partition or account, a bad option): names it.
class SlurmRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SlurmQueue {
 public:
  SlurmQueue(std::chrono::milliseconds poll_interval, std::chrono::milliseconds command_limit);

  // Runs `sbatch --version`: SlurmUnavailable naming the problem when Slurm's commands are not
  // there (not on PATH) or do not run.
  void check_commands();

  // sbatch argv (sbatch_command, job/slurm_batch.hpp); the new batch job's id.
  std::string submit(const std::vector<std::string>& argv);
  // The id of a batch job named `name` that is still pending or running (not completing), other
  // than `except` (one already given up), if any.
  std::optional<std::string> find_live(const std::string& name, const std::string& except);
  // scancel: false (and a warning in the log) when scancel failed.
  bool cancel(const std::string& slurm_job_id);

  // Followed batch jobs are asked about together.
  void follow(const std::string& slurm_job_id);
  void unfollow(const std::string& slurm_job_id);
  // The batch job's status, at most poll_interval old; nullopt when neither squeue nor sacct
  // knows it (it ended long ago, or sacct is off). Throws SlurmUnavailable.
  std::optional<SlurmJobStatus> status(const std::string& slurm_job_id);

 private:
  void refresh();  // with mutex_ held
  std::optional<SlurmJobStatus> ask_sacct(const std::string& slurm_job_id);

  std::chrono::milliseconds poll_interval_;
  std::chrono::milliseconds command_limit_;
  std::mutex mutex_;
  std::set<std::string> followed_;
  std::map<std::string, SlurmJobStatus> known_;
  std::optional<std::chrono::steady_clock::time_point> refreshed_at_;
  std::set<std::string> asked_;  // the ids the last refresh asked about
  std::string last_error_;       // of the last refresh, empty when it worked
};

}  // namespace fourpop::server
