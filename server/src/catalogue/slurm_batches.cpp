// The Slurm batch job of each job run by `fourpopd --executor slurm` (table slurm_batches, schema
// version 4): what lets a daemon that starts again follow a batch job instead of submitting the
// job twice (job/slurm_executor.cpp).
#include "catalogue/catalogue.hpp"

namespace fourpop::catalogue {

void Catalogue::record_slurm_submission(const std::string& job_id, const std::string& slurm_job_id,
                                        const std::string& how) {
  std::lock_guard lock(writer_mutex_);
  WriteTransaction transaction(*writer_);
  {
    auto running = writer_->prepare("SELECT 1 FROM jobs WHERE id = ? AND state = 'RUNNING'");
    running.bind(1, job_id);
    if (!running.step())
      throw server::FailedPrecondition("job " + job_id + " is not RUNNING: its Slurm batch job " +
                                       slurm_job_id + " is not recorded");
  }
  const std::string now = server::utc_now();
  auto upsert = writer_->prepare(
      "INSERT INTO slurm_batches (job_id, slurm_job_id, submissions, followed, submitted_at) "
      "VALUES (?, ?, 1, 1, ?) ON CONFLICT (job_id) DO UPDATE SET slurm_job_id = "
      "excluded.slurm_job_id, "
      "submissions = submissions + 1, followed = 1, submitted_at = excluded.submitted_at "
      "RETURNING submissions");
  upsert.bind(1, job_id).bind(2, slurm_job_id).bind(3, now);
  upsert.step();
  const std::int64_t submissions = upsert.column_int(0);
  upsert.reset();
  insert_event(
      job_id, JobState::running, JobState::running,
      how + " batch job " + slurm_job_id + " (submission " + std::to_string(submissions) + ")",
      now);
  transaction.commit();
}

void Catalogue::release_slurm_batch(const std::string& job_id) {
  std::lock_guard lock(writer_mutex_);
  WriteTransaction transaction(*writer_);
  auto update = writer_->prepare("UPDATE slurm_batches SET followed = 0 WHERE job_id = ?");
  update.bind(1, job_id);
  update.run();
  transaction.commit();
}

std::optional<SlurmBatch> Catalogue::slurm_batch(const std::string& job_id) {
  ReaderLease reader(*this);
  auto select = reader->prepare(
      "SELECT slurm_job_id, submissions, followed FROM slurm_batches WHERE job_id = ?");
  select.bind(1, job_id);
  if (!select.step()) return std::nullopt;
  return SlurmBatch{select.column_text(0), static_cast<std::uint32_t>(select.column_int(1)),
                    select.column_int(2) != 0};
}

}  // namespace fourpop::catalogue
