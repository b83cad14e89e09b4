#include "job/job_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "fourpop/analysis/settling.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/error.hpp"
#include "job/local_executor.hpp"

namespace fourpop::server {
namespace {

// SpecError::what() is "field: message"; a sweep re-raises it with the grid point in front.
std::string spec_error_message(const SpecError& error) {
  const std::string what = error.what();
  const std::string prefix = error.field() + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

}  // namespace

JobService::JobService(catalogue::Catalogue& catalogue, CollisionRunner runner,
                       JobServiceOptions options)
    : JobService(catalogue,
                 std::make_unique<LocalExecutor>(std::move(runner), options.data_dir,
                                                 options.checkpoint_interval_s),
                 options) {}

JobService::JobService(catalogue::Catalogue& catalogue, std::unique_ptr<JobExecutor> executor,
                       JobServiceOptions options)
    : catalogue_(catalogue),
      executor_(std::move(executor)),
      options_(std::move(options)),
      id_generator_(std::random_device{}()) {
  if (options_.workers == 0) options_.workers = 1;
}

JobService::~JobService() {
  stop();
}

void JobService::start() {
  {
    std::lock_guard lock(mutex_);
    if (started_) return;
    started_ = true;
    stopping_ = false;
  }
  checkpoint_on_stop_ = false;
  try {
    executor_->prepare();
  } catch (...) {
    std::lock_guard lock(mutex_);
    started_ = false;
    throw;
  }
  const int requeued = catalogue_.requeue_running(
      "requeued at daemon start: it was RUNNING when the previous daemon stopped");
  if (requeued > 0)
    spdlog::warn("requeued {} job(s) left RUNNING by the previous daemon", requeued);
  for (unsigned i = 0; i < options_.workers; ++i)
    workers_.emplace_back([this, i] { worker_loop(i); });
  spdlog::info("{} worker(s) started, {} thread(s) per job, {} executor", options_.workers,
               options_.threads_per_job, executor_->name());
}

void JobService::stop() {
  {
    std::lock_guard lock(mutex_);
    if (!started_) return;
    stopping_ = true;
    checkpoint_on_stop_ = true;  // before the stops: each running job saves as it stops
    for (auto& [id, running] : running_) running.stop.request_stop();
  }
  work_available_.notify_all();
  notify_change();
  for (auto& worker : workers_)
    if (worker.joinable()) worker.join();
  workers_.clear();
  std::lock_guard lock(mutex_);
  retry_unstored();
  {
    std::lock_guard held(unstored_mutex_);
    for (const auto& [id, end] : unstored_)
      spdlog::error(
          "job {} stays RUNNING in the catalogue: its end ({}) could not be stored; the next "
          "start requeues it",
          id, job_state_name(end.state));
    unstored_.clear();
  }
  started_ = false;
}

bool JobService::stopping() {
  std::lock_guard lock(mutex_);
  return stopping_;
}

std::string JobService::new_id(const char* prefix) {
  std::lock_guard lock(id_mutex_);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%s-%012" PRIx64, prefix,
                static_cast<std::uint64_t>(id_generator_() & 0xffffffffffffull));
  return buffer;
}

CollisionSpec JobService::resolve(const SubmittedSpec& submitted, const std::string& job_id) {
  CollisionSpec spec = submitted.spec;
  if (!spec.snapshots.directory.empty()) {
    const std::filesystem::path requested(spec.snapshots.directory);
    if (options_.data_dir.empty())
      throw SpecError("snapshots.directory",
                      "this daemon has no --data-dir, so it writes no snapshots (leave it empty)");
    if (requested.is_absolute() || std::any_of(requested.begin(), requested.end(),
                                               [](const auto& part) { return part == ".."; }))
      throw SpecError(
          "snapshots.directory",
          "must be a relative path without '..' (it is placed under the daemon's data directory)");
    spec.snapshots.directory =
        (std::filesystem::path(options_.data_dir) / "snapshots" / job_id / requested).string();
  }
  // The thread count becomes part of the stored spec, so a job shows (and its provenance records)
  // what it ran with, whatever --threads-per-job the daemon has later.
  if (!submitted.threads_set) spec.numerics.threads = options_.threads_per_job;
  return spec;
}

catalogue::NewJob new_job_record(std::string id, const CollisionSpec& spec, int priority) {
  const double end_time_s = spec.end_time_s ? *spec.end_time_s : end_time_cap_s(spec);
  return {std::move(id),
          spec,
          api::canonical_spec_json(spec),
          api::to_json(api::to_proto(spec), false),
          priority,
          end_time_s};
}

void JobService::check_limits(const CollisionSpec& spec, const std::string& where) {
  validate_spec(spec, kMaxParticlesPerRun);  // field ranges: SpecError -> INVALID_ARGUMENT
  const std::uint64_t particles = estimated_particle_count(spec);
  if (particles > options_.max_particles)
    throw ResourceExhausted(where + "about " + std::to_string(particles) +
                            " particles exceed this daemon's --max-particles " +
                            std::to_string(options_.max_particles) +
                            " (raise lattice_spacing_m or shrink the bodies)");
}

catalogue::Submitted JobService::submit(const SubmittedSpec& submitted, int priority) {
  const std::string id = new_id("job");
  const CollisionSpec spec = resolve(submitted, id);
  check_limits(spec, "");
  auto results = catalogue_.submit({new_job_record(id, spec, priority)}, options_.code_version,
                                   options_.max_queued);
  if (!results.front().duplicate) {
    spdlog::info("job {} queued (priority {})", results.front().job.id, priority);
    notify_change();
    work_available_.notify_one();
  }
  return results.front();
}

SweepResult JobService::submit_sweep(const SubmittedSpec& base, const SweepAxes& axes, int priority,
                                     const std::string& grid_json) {
  const std::uint64_t size = sweep_size(axes);
  if (size > options_.max_queued)
    throw ResourceExhausted("the sweep has " + std::to_string(size) +
                            " points, more than --max-queued " +
                            std::to_string(options_.max_queued));
  if (!base.spec.snapshots.directory.empty())
    throw SpecError("snapshots.directory", "sweeps write no snapshots (leave it empty)");
  const CollisionSpec base_spec = resolve(base, "");
  auto points = expand_sweep(base_spec, axes);
  std::vector<catalogue::NewJob> jobs;
  std::map<std::string, std::size_t> seen;  // canonical spec -> first index (repeated grid values)
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto& point = points[i];  // non-const only for the axis accessors, which read here
    std::ostringstream where;
    where << "sweep point " << i << " (";
    for (const SweepAxis& axis : kSweepAxes)
      where << (&axis == kSweepAxes ? "" : ", ") << axis.spec_field << '=' << axis.field(point);
    where << "): ";
    try {
      check_limits(point, where.str());
    } catch (const SpecError& error) {
      throw SpecError(error.field(), where.str() + spec_error_message(error));
    }
    catalogue::NewJob job = new_job_record(new_id("job"), point, priority);
    if (!seen.emplace(job.canonical_spec, i).second) continue;
    jobs.push_back(std::move(job));
  }
  catalogue::SweepRecord sweep{new_id("sweep"), api::to_json(api::to_proto(base_spec), false),
                               grid_json.empty() ? std::string("{}") : grid_json};
  SweepResult result{sweep.id,
                     catalogue_.submit(jobs, options_.code_version, options_.max_queued, sweep)};
  spdlog::info("sweep {} submitted: {} point(s)", sweep.id, result.jobs.size());
  notify_change();
  work_available_.notify_all();
  return result;
}

Job JobService::cancel(const std::string& job_id, std::chrono::milliseconds wait) {
  {
    std::lock_guard lock(mutex_);
    {
      std::lock_guard held(unstored_mutex_);
      if (const auto unstored = unstored_.find(job_id); unstored != unstored_.end())
        throw FailedPrecondition("job " + job_id + " has ended " +
                                 job_state_name(unstored->second.state) +
                                 " (not yet in the catalogue, which refuses writes)");
    }
    const auto running = running_.find(job_id);
    const Job current = catalogue_.get_job(job_id);  // NotFound for an unknown id
    // A job whose end is recorded is finished even while its worker has not let go of it yet.
    const bool still_running = running != running_.end() && !is_finished(current.state);
    // RUNNING in the catalogue with no worker here: not "queued", and not ours to cancel.
    if (running == running_.end() && current.state == JobState::running)
      throw FailedPrecondition("job " + job_id + " is RUNNING in another daemon");
    if (!still_running) {
      // Claims happen under mutex_, so a job not in running_ cannot start while we look.
      if (catalogue_.record_cancelled(job_id, "cancelled by request while queued")) {
        spdlog::info("job {} cancelled while queued", job_id);
        executor_->release(job_id);
        notify_change();
        return catalogue_.get_job(job_id);
      }
      Job job = catalogue_.get_job(job_id);  // NotFound for an unknown id
      if (job.state == JobState::cancelled) return job;
      if (job.state == JobState::running)
        throw FailedPrecondition("job " + job_id + " is RUNNING in another daemon");
      throw FailedPrecondition("job " + job_id + " is already " + job_state_name(job.state));
    }
    running->second.cancel_requested = true;
    running->second.stop.request_stop();
    spdlog::info("job {} asked to stop", job_id);
  }
  const auto deadline = std::chrono::steady_clock::now() + wait;
  std::uint64_t seen = change_count();
  for (;;) {
    Job job = catalogue_.get_job(job_id);
    if (is_finished(job.state) || std::chrono::steady_clock::now() >= deadline) return job;
    seen = wait_for_change(seen, std::chrono::milliseconds(100));
  }
}

std::uint64_t JobService::change_count() {
  std::lock_guard lock(change_mutex_);
  return change_count_;
}

std::uint64_t JobService::wait_for_change(std::uint64_t seen, std::chrono::milliseconds timeout) {
  if (stopping()) return change_count();
  std::unique_lock lock(change_mutex_);
  changed_.wait_for(lock, timeout, [&] { return change_count_ != seen; });
  return change_count_;
}

void JobService::notify_change() {
  {
    std::lock_guard lock(change_mutex_);
    ++change_count_;
  }
  changed_.notify_all();
}

void JobService::worker_loop(unsigned index) {
  spdlog::debug("worker {} started", index);
  for (;;) {
    std::optional<Job> job;
    std::stop_source stop;
    {
      std::unique_lock lock(mutex_);
      if (stopping_) break;
      retry_unstored();
      try {
        job = catalogue_.claim_next();
      } catch (const std::exception& error) {
        spdlog::error("worker {}: cannot claim a job: {}", index, error.what());
      }
      if (!job) {
        // Polls once a second as well, for jobs another process put into the same catalogue.
        work_available_.wait_for(lock, std::chrono::seconds(1));
        continue;
      }
      running_.emplace(job->id, RunningJob{stop, false});
    }
    notify_change();
    run_job(*job, stop);
    {
      std::lock_guard lock(mutex_);
      running_.erase(job->id);
    }
    try {
      if (is_finished(catalogue_.get_job(job->id).state)) executor_->release(job->id);
    } catch (const std::exception& error) {
      spdlog::warn("job {}: its state could not be read after its run: {}", job->id, error.what());
    }
    notify_change();
  }
  spdlog::debug("worker {} stopped", index);
}

void JobService::run_job(const Job& job, std::stop_source stop) {
  const std::string& id = job.id;
  spdlog::info("job {} running (attempt {})", id, job.attempts);
  auto last_write = std::chrono::steady_clock::now() - options_.progress_interval;
  // The newest progress seen, stored or not: a failed job keeps its last step.
  std::optional<JobProgress> latest, stored;
  const ProgressCallback progress = [&](const SimulationProgress& p) {
    latest = p;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_write < options_.progress_interval) return;
    last_write = now;
    try {
      catalogue_.record_progress(id, *latest);
      stored = latest;
      notify_change();
    } catch (const std::exception& error) {
      // Progress is advisory: a failed write must not fail the run.
      spdlog::warn("job {}: progress not stored: {}", id, error.what());
    }
  };
  auto cancel_requested = [&] {
    std::lock_guard lock(mutex_);
    const auto running = running_.find(id);
    return running != running_.end() && running->second.cancel_requested;
  };
  auto fail = [&](const std::string& message) {
    spdlog::warn("job {} failed: {}", id, message);
    try {
      if (latest && (!stored || stored->step != latest->step))
        catalogue_.record_progress(id, *latest);
    } catch (const std::exception& error) {
      spdlog::warn("job {}: last progress not stored: {}", id, error.what());
    }
    record_end_or_keep(id, {JobState::failed, message});
  };
  JobRun run{progress, stop.get_token(), cancel_requested,
             [this, &id](const std::string& note) {
               try {
                 catalogue_.record_note(id, note);
                 notify_change();
               } catch (const std::exception& error) {
                 spdlog::warn("job {}: event not stored ({}): {}", id, note, error.what());
               }
             },
             &checkpoint_on_stop_};
  try {
    v1::Outcome message = executor_->run(job, run);
    if (cancel_requested()) {
      record_end_or_keep(id, {JobState::cancelled,
                              "cancelled by request while running (its run had just finished)"});
      return;
    }
    message.set_job_id(id);
    try {
      // A full disk or a lock held elsewhere may clear: the outcome is retried before the job is
      // given up as FAILED (docs/service.md, "Storage failures").
      if (const auto error =
              store_end(id, "the outcome", [&] { catalogue_.record_success(id, message); })) {
        fail("the outcome could not be stored (" + std::to_string(options_.storage_attempts) +
             " attempts): " + *error);
      } else {
        spdlog::info("job {} succeeded ({} steps, {:.1f} s wall)", id,
                     message.diagnostics().steps(), message.diagnostics().wall_time_s());
      }
    } catch (const FailedPrecondition& error) {
      spdlog::warn("{}", error.what());
    }
  } catch (const Checkpointed& stopped) {
    // The daemon stopped it with a checkpoint: the next start resumes it from there.
    end_interrupted(id, cancel_requested(),
                    "; checkpoint at step " + std::to_string(stopped.step()) + " to resume from");
  } catch (const Cancelled&) {
    end_interrupted(id, cancel_requested(), "");
  } catch (const RunLost& lost) {
    end_interrupted(id, cancel_requested(), "", lost.what());
  } catch (const ExecutorFailure& error) {
    fail(error.what());
  } catch (const SpecError& error) {
    fail(std::string("invalid spec: ") + error.what());
  } catch (const SimulationError& error) {
    fail(std::string("simulation failed: ") + error.what());
  } catch (const InvariantViolation& error) {
    fail(std::string("analysis invariant violated (a bug, please report): ") + error.what());
  } catch (const std::exception& error) {
    fail(std::string("internal error: ") + error.what());
  } catch (...) {
    fail("internal error: unknown exception");
  }
}

Job JobService::get(const std::string& job_id) {
  Job job = catalogue_.get_job(job_id);
  std::lock_guard lock(unstored_mutex_);
  const auto unstored = unstored_.find(job_id);
  if (unstored == unstored_.end() || job.state != JobState::running) return job;
  job.state = unstored->second.state;
  if (job.state == JobState::failed)
    job.error = unstored->second.reason +
                " [not yet in the catalogue, which refuses writes: fourpopd retries once a "
                "second; a restart before that requeues the job]";
  return job;
}

void JobService::end_interrupted(const std::string& id, bool cancel_requested,
                                 const std::string& checkpoint_note, const std::string& lost) {
  const std::string reason = lost.empty()
                                 ? "requeued: the daemon stopped while it ran" + checkpoint_note
                                 : "requeued: " + lost;
  if (cancel_requested) {
    record_end_or_keep(id, {JobState::cancelled, "cancelled by request while running"});
  } else if (const auto error =
                 store_end(id, "the requeue", [&] { catalogue_.requeue(id, reason); })) {
    spdlog::error("job {} stays RUNNING in the catalogue ({}); the next start requeues it", id,
                  *error);
  } else if (!lost.empty()) {
    spdlog::warn("job {} {}", id, reason);
    work_available_.notify_one();
  } else {
    spdlog::info("job {} interrupted by shutdown{}, back in the queue", id, checkpoint_note);
  }
}

std::optional<std::string> JobService::store_end(const std::string& job_id, const char* what,
                                                 const std::function<void()>& write) {
  auto delay = options_.storage_retry_delay;
  const unsigned attempts = std::max(1u, options_.storage_attempts);
  for (unsigned attempt = 1;; ++attempt) {
    try {
      write();
      return std::nullopt;
    } catch (const FailedPrecondition&) {
      throw;
    } catch (const std::exception& error) {
      if (attempt >= attempts || stopping()) {
        spdlog::error("job {}: {} not stored ({} attempt(s)): {}", job_id, what, attempt,
                      error.what());
        return std::string(error.what());
      }
      spdlog::warn("job {}: {} not stored (attempt {} of {}), again in {} ms: {}", job_id, what,
                   attempt, attempts, delay.count(), error.what());
      std::unique_lock lock(mutex_);
      work_available_.wait_for(lock, delay, [&] { return stopping_; });
      delay = std::min(delay * 2, std::chrono::milliseconds(8000));
    }
  }
}

void JobService::record_end_or_keep(const std::string& job_id, UnstoredEnd end) {
  const bool failed = end.state == JobState::failed;
  const auto error = store_end(job_id, failed ? "the failure" : "the cancellation", [&] {
    if (failed)
      catalogue_.record_failure(job_id, end.reason);
    else
      catalogue_.record_cancelled(job_id, end.reason);
  });
  if (!error) {
    if (!failed) spdlog::info("job {} cancelled", job_id);
    return;
  }
  spdlog::error("job {}: its end ({}) is kept in memory and retried once a second", job_id,
                job_state_name(end.state));
  std::lock_guard lock(unstored_mutex_);
  unstored_[job_id] = std::move(end);
}

void JobService::retry_unstored() {
  std::map<std::string, UnstoredEnd> pending;
  {
    std::lock_guard lock(unstored_mutex_);
    pending = unstored_;
  }
  bool changed = false;
  for (const auto& [id, end] : pending) {
    try {
      if (end.state == JobState::failed)
        catalogue_.record_failure(id, end.reason);
      else
        catalogue_.record_cancelled(id, end.reason);
    } catch (const std::exception&) {
      continue;  // still refused: next time
    }
    spdlog::info("job {}: its end ({}) is stored now", id, job_state_name(end.state));
    std::lock_guard lock(unstored_mutex_);
    unstored_.erase(id);
    changed = true;
  }
  if (changed) notify_change();
}

}  // namespace fourpop::server
