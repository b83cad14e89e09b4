#pragma once
// The `local` executor (job/job_executor.hpp), fourpopd's default: the claimed job runs in the
// worker thread, through the collision runner (run_collision in production: job/core_runner.hpp),
// with its checkpoint under the data directory (job/job_checkpoint.hpp) to resume from after a
// stop, a crash or a kill.
#include <string>

#include "catalogue/catalogue.hpp"
#include "job/job_executor.hpp"
#include "job/job_service.hpp"

namespace fourpop::server {

class LocalExecutor final : public JobExecutor {
 public:
  // Checkpoints as JobServiceOptions::data_dir and checkpoint_interval_s say.
  LocalExecutor(CollisionRunner runner, std::string data_dir, double checkpoint_interval_s);

  const char* name() const override { return "local"; }
  void prepare() override;
  v1::Outcome run(const Job& job, const JobRun& run) override;
  void release(const std::string& job_id) override;

 private:
  CollisionRunner runner_;
  std::string data_dir_;
  double checkpoint_interval_s_;
};

}  // namespace fourpop::server
