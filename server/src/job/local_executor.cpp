#include "job/local_executor.hpp"

#include <utility>

#include "fourpop/api/convert.hpp"
#include "fourpop/error.hpp"
#include "job/job_checkpoint.hpp"

namespace fourpop::server {

LocalExecutor::LocalExecutor(CollisionRunner runner, std::string data_dir,
                             double checkpoint_interval_s)
    : runner_(std::move(runner)),
      data_dir_(std::move(data_dir)),
      checkpoint_interval_s_(checkpoint_interval_s) {}

void LocalExecutor::prepare() {
  prepare_job_checkpoints(data_dir_, checkpoint_interval_s_);
}

v1::Outcome LocalExecutor::run(const Job& job, const JobRun& run) {
  // Resumed from when a requeued job runs again, removed once the job has ended.
  JobCheckpoint checkpoint(data_dir_, checkpoint_interval_s_, job.id, run.checkpoint_on_stop,
                           run.note);
  try {
    return api::to_proto(runner_(job.spec, run.progress, run.stop, checkpoint.options()));
  } catch (const Checkpointed&) {
    // The daemon stopped it with a checkpoint: the next start resumes it from there.
    checkpoint.keep(!run.cancel_requested());
    throw;
  } catch (const Cancelled&) {
    // A stop without a checkpoint keeps an older one, if any, for the requeued run.
    checkpoint.keep(!run.cancel_requested());
    throw;
  }
}

void LocalExecutor::release(const std::string&) {
  // A local run never outlives its worker: nothing is held for a job that is not running.
}

}  // namespace fourpop::server
