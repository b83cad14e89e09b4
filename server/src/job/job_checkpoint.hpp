#pragma once
// A running job's checkpoint (docs/deploy.md, "Checkpoints"; the file: fourpop/io/checkpoint.hpp):
// where it lives under the daemon's data directory, the options its run gets (its resume and
// a refused checkpoint become the job's RUNNING -> RUNNING events), and the file's removal once
// the job has ended. The local executor (job/local_executor.cpp) keeps one per running job.
#include <atomic>
#include <functional>
#include <string>

#include "fourpop/simulation.hpp"

namespace fourpop::server {

// <data_dir>/checkpoints/<job id>.ckpt; empty (no checkpoints) without a data_dir or when
// interval_s is not > 0.
std::string job_checkpoint_path(const std::string& data_dir, double interval_s,
                                const std::string& job_id);

// Creates <data_dir>/checkpoints when checkpoints are on, and says so in the log.
void prepare_job_checkpoints(const std::string& data_dir, double interval_s);

class JobCheckpoint {
 public:
  // The checkpoint of `job_id`: every `interval_s`, and when `on_stop` is set (the daemon
  // stopping). Its events go to the log, and its resume or refusal into the catalogue
  // through `note` (the job's RUNNING -> RUNNING event, Catalogue::record_note).
  JobCheckpoint(const std::string& data_dir, double interval_s, const std::string& job_id,
                const std::atomic<bool>* on_stop, std::function<void(const std::string&)> note);
  // Removes the file unless keep() was called (a job requeued to resume from it).
  ~JobCheckpoint();
  JobCheckpoint(const JobCheckpoint&) = delete;
  JobCheckpoint& operator=(const JobCheckpoint&) = delete;

  const CheckpointOptions& options() const noexcept { return options_; }
  void keep(bool keep = true) noexcept { keep_ = keep; }

 private:
  CheckpointOptions options_;
  bool keep_ = false;
};

}  // namespace fourpop::server
