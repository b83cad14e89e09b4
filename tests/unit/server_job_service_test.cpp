// The job service with an injected runner (the queue's behaviour, not the physics): ordering,
// validation and caps, dedup, sweeps, cancellation, failure handling, requeue on stop and start.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "catalogue/sqlite.hpp"
#include "fourpop/analysis/settling.hpp"
#include "fourpop/error.hpp"
#include "fourpop/v1/service.pb.h"
#include "job/job_service.hpp"
#include "support/fixtures.hpp"

namespace fourpop::server {
namespace {

using namespace std::chrono_literals;
using testing::eventually;
using testing::TempDir;
using testing::tiny_spec;

// A runner that records what it ran and can be held at a gate until the test opens it. While
// held it polls its stop token like the core does and throws Cancelled when asked to stop.
class ScriptedRunner {
 public:
  CollisionRunner runner() {
    return [this](const CollisionSpec& spec, const ProgressCallback& progress, std::stop_token stop,
                  const CheckpointOptions&) {
      {
        std::unique_lock lock(mutex_);
        ran_.push_back(spec.velocity_mps);
        threads_.push_back(spec.numerics.threads);
        ++started_;
        changed_.notify_all();
        while (held_) {
          if (stop.stop_requested()) throw Cancelled();
          changed_.wait_for(lock, 5ms);
          progress(
              SimulationProgress{0.001, spec.end_time_s.value_or(0.0), 10, 560, 1.0, "contact"});
        }
      }
      if (stop.stop_requested()) throw Cancelled();
      if (spec.velocity_mps == 13.0) throw SimulationError("time step collapsed");
      if (spec.velocity_mps == 14.0) throw 42;  // not even an exception class
      return testing::stand_in_outcome(spec);
    };
  }
  void hold() {
    std::lock_guard lock(mutex_);
    held_ = true;
  }
  void release() {
    std::lock_guard lock(mutex_);
    held_ = false;
    changed_.notify_all();
  }
  bool wait_started(int count) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, 10s, [&] { return started_ >= count; });
  }
  std::vector<double> ran() {
    std::lock_guard lock(mutex_);
    return ran_;
  }
  std::vector<std::uint32_t> threads() {
    std::lock_guard lock(mutex_);
    return threads_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool held_ = false;
  int started_ = 0;
  std::vector<double> ran_;
  std::vector<std::uint32_t> threads_;
};

// Holds the catalogue's write lock from a second connection until released: the daemon's writes
// are refused, as on a full disk, while its reads go on (WAL).
class WriteBlocker {
 public:
  explicit WriteBlocker(const std::string& path) : connection_(path, false, 0) {
    connection_.execute("BEGIN EXCLUSIVE");
  }
  ~WriteBlocker() { release(); }
  void release() {
    if (held_) connection_.execute("ROLLBACK");
    held_ = false;
  }

 private:
  catalogue::Connection connection_;
  bool held_ = true;
};

JobServiceOptions options(unsigned workers = 1) {
  JobServiceOptions o;
  o.workers = workers;
  o.threads_per_job = 2;
  o.max_particles = 100'000;
  o.max_queued = 50;
  o.progress_interval = 20ms;
  return o;
}

bool finished(JobService& service, const std::string& id) {
  return is_finished(service.get(id).state);
}

TEST(ServerJobService, RunsByPriorityThenSubmissionOrder) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  script.hold();
  service.start();
  const auto blocker = service.submit({tiny_spec(1.0), false}, 0).job.id;
  ASSERT_TRUE(script.wait_started(1));
  std::vector<std::string> ids;
  ids.push_back(service.submit({tiny_spec(2.0), false}, 0).job.id);
  ids.push_back(service.submit({tiny_spec(3.0), false}, 9).job.id);
  ids.push_back(service.submit({tiny_spec(4.0), false}, 9).job.id);
  ids.push_back(service.submit({tiny_spec(5.0), false}, 3).job.id);
  script.release();
  for (const auto& id : ids) EXPECT_TRUE(eventually([&] { return finished(service, id); }));
  EXPECT_EQ(script.ran(), (std::vector<double>{1.0, 3.0, 4.0, 5.0, 2.0}));
  for (const auto& id : ids) EXPECT_EQ(service.get(id).state, JobState::succeeded);
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerJobService, RefusesInvalidSpecsNamingTheFieldAndEnforcesCaps) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  auto spec = tiny_spec();
  spec.projectile.filling_factor = 0.9;
  try {
    service.submit({spec, false}, 0);
    FAIL() << "accepted filling factor 0.9";
  } catch (const SpecError& error) {
    EXPECT_EQ(error.field(), "projectile.filling_factor");
  }
  auto big = tiny_spec();
  big.lattice_spacing_m = 0.0005;  // ~1e6 particles > the test cap of 1e5
  EXPECT_THROW(service.submit({big, false}, 0), ResourceExhausted);
  // the queue cap (the service is not started, so nothing leaves the queue)
  for (int i = 0; i < 50; ++i) service.submit({tiny_spec(1.0 + i), false}, 0);
  EXPECT_THROW(service.submit({tiny_spec(99.0), false}, 0), ResourceExhausted);
  EXPECT_EQ(catalogue.count_jobs(JobState::queued), 50u);
}

// φ = 1e-300 was inside the declared (0, 0.58) and the job failed at step 0 with NaN. The lower
// bound is the material's φ_min, the loosest packing its compressive strength Σ(φ) describes
// (docs/model.md §3): below it the submission is refused naming the field and the range.
TEST(ServerJobService, RefusesAFillingFactorBelowTheMaterialsPhiMin) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  for (const double phi : {1e-300, 0.05, 0.1199}) {
    auto spec = tiny_spec();
    spec.target.filling_factor = phi;
    try {
      service.submit({spec, false}, 0);
      ADD_FAILURE() << "accepted filling factor " << phi;
    } catch (const SpecError& error) {
      EXPECT_EQ(error.field(), "target.filling_factor");
      const std::string what = error.what();
      EXPECT_NE(what.find("φ_min = 0.12"), std::string::npos) << what;
      EXPECT_NE(what.find("allowed range [0.12, 0.58)"), std::string::npos) << what;
    }
  }
  auto loosest = tiny_spec(2.0);
  loosest.projectile.filling_factor = 0.12;
  EXPECT_NO_THROW(service.submit({loosest, false}, 0));
  // A material whose Σ(φ) reaches looser packings takes them.
  auto looser = tiny_spec(3.0);
  looser.material.overrides["filling_factor_min"] = 0.05;
  looser.target.filling_factor = 0.08;
  EXPECT_NO_THROW(service.submit({looser, false}, 0));
}

// A job whose outcome could not be stored stayed RUNNING for ever: the worker let go of it, so
// watch never ended, a stop did not requeue it and cancel recorded "cancelled while queued". Now
// the outcome is retried with backoff and stored once the catalogue takes writes again.
TEST(ServerJobService, AnOutcomeTheCatalogueRefusesAtFirstIsStoredOnARetry) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"), catalogue::CatalogueOptions{20});
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  script.hold();
  service.start();
  const auto id = service.submit({tiny_spec(1.0), false}, 0).job.id;
  ASSERT_TRUE(script.wait_started(1));
  WriteBlocker blocker(dir.file("c.db"));
  script.release();
  std::this_thread::sleep_for(400ms);  // the first attempts to store the outcome are refused
  EXPECT_EQ(catalogue.get_job(id).state, JobState::running);
  blocker.release();
  EXPECT_TRUE(eventually([&] { return finished(service, id); }, 20s));
  EXPECT_EQ(catalogue.get_job(id).state, JobState::succeeded) << catalogue.get_job(id).error;
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

// When the outcome cannot be stored after every attempt, the job ends FAILED with the reason: at
// once for watchers and cancel (the service answers from memory while the catalogue still
// refuses), and in the catalogue as soon as it takes the write.
TEST(ServerJobService, AnOutcomeThatCannotBeStoredEndsTheJobFailedWithTheReason) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"), catalogue::CatalogueOptions{20});
  ScriptedRunner script;
  auto o = options();
  o.storage_attempts = 3;
  o.storage_retry_delay = 20ms;
  JobService service(catalogue, script.runner(), o);
  script.hold();
  service.start();
  const auto id = service.submit({tiny_spec(1.0), false}, 0).job.id;
  ASSERT_TRUE(script.wait_started(1));
  auto blocker = std::make_unique<WriteBlocker>(dir.file("c.db"));
  script.release();
  ASSERT_TRUE(eventually([&] { return finished(service, id); }, 20s));
  const Job seen = service.get(id);
  EXPECT_EQ(seen.state, JobState::failed);
  EXPECT_NE(seen.error.find("the outcome could not be stored"), std::string::npos) << seen.error;
  EXPECT_NE(seen.error.find("not yet in the catalogue"), std::string::npos) << seen.error;
  EXPECT_EQ(catalogue.get_job(id).state, JobState::running);
  EXPECT_THROW(service.cancel(id), FailedPrecondition);
  blocker.reset();
  EXPECT_TRUE(eventually([&] { return catalogue.get_job(id).state == JobState::failed; }, 20s));
  const Job stored = catalogue.get_job(id);
  EXPECT_NE(stored.error.find("the outcome could not be stored"), std::string::npos)
      << stored.error;
  EXPECT_EQ(stored.error.find("not yet in the catalogue"), std::string::npos) << stored.error;
  EXPECT_EQ(service.get(id).error, stored.error);
  EXPECT_TRUE(catalogue.check_integrity().ok());
  // The queue goes on.
  const auto next = service.submit({tiny_spec(2.0), false}, 0).job.id;
  EXPECT_TRUE(eventually([&] { return finished(service, next); }, 20s));
  EXPECT_EQ(service.get(next).state, JobState::succeeded);
}

TEST(ServerJobService, DuplicateSubmissionReturnsTheSameJob) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  const auto first = service.submit({tiny_spec(2.0), false}, 0);
  const auto second = service.submit({tiny_spec(2.0), false}, 5);
  EXPECT_FALSE(first.duplicate);
  EXPECT_TRUE(second.duplicate);
  EXPECT_EQ(first.job.id, second.job.id);
  EXPECT_EQ(catalogue.count_jobs(JobState::queued), 1u);
}

TEST(ServerJobService, ThreadsPerJobAppliesOnlyWhenTheSpecDoesNotSetThreads) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  service.start();
  auto own = tiny_spec(2.0);
  own.numerics.threads = 1;
  const auto a = service.submit({tiny_spec(1.0), false}, 1).job.id;
  const auto b = service.submit({own, true}, 0).job.id;
  EXPECT_TRUE(eventually([&] { return finished(service, a) && finished(service, b); }));
  EXPECT_EQ(script.threads(), (std::vector<std::uint32_t>{2, 1}));
}

TEST(ServerJobService, CancelsQueuedAtOnceAndRunningWithinASecond) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  script.hold();
  service.start();
  const auto running = service.submit({tiny_spec(1.0), false}, 0).job.id;
  ASSERT_TRUE(script.wait_started(1));
  const auto queued = service.submit({tiny_spec(2.0), false}, 0).job.id;

  EXPECT_EQ(service.cancel(queued).state, JobState::cancelled);
  const auto start = std::chrono::steady_clock::now();
  const Job cancelled = service.cancel(running);
  EXPECT_EQ(cancelled.state, JobState::cancelled);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 1s);
  EXPECT_EQ(service.cancel(running).state, JobState::cancelled);  // idempotent
  EXPECT_THROW(service.cancel("job-unknown"), NotFound);
  script.release();
  // the cancelled queued job never ran
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(script.ran(), std::vector<double>{1.0});
  // progress was stored while it ran
  bool progressed = false;
  for (const auto& event : catalogue.events(running)) progressed |= event.to == JobState::running;
  EXPECT_TRUE(progressed);
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerJobService, FailuresAreRecordedAndTheWorkerCarriesOn) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  service.start();
  const auto collapses = service.submit({tiny_spec(13.0), false}, 2).job.id;
  const auto throws_int = service.submit({tiny_spec(14.0), false}, 1).job.id;
  const auto fine = service.submit({tiny_spec(3.0), false}, 0).job.id;
  // Several workers may run them in any order: wait for all three, not only the last queued.
  EXPECT_TRUE(eventually([&] {
    return finished(service, fine) && finished(service, collapses) && finished(service, throws_int);
  }));
  const Job failed = service.get(collapses);
  EXPECT_EQ(failed.state, JobState::failed);
  EXPECT_NE(failed.error.find("time step collapsed"), std::string::npos);
  EXPECT_EQ(service.get(throws_int).state, JobState::failed);
  EXPECT_EQ(service.get(fine).state, JobState::succeeded);
  EXPECT_THROW(service.cancel(fine), FailedPrecondition);
  // a FAILED job does not block a resubmission of the same spec
  const auto again = service.submit({tiny_spec(13.0), false}, 0);
  EXPECT_FALSE(again.duplicate);
  EXPECT_NE(again.job.id, collapses);
  EXPECT_TRUE(eventually([&] { return finished(service, again.job.id); }));
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerJobService, StopRequeuesTheRunningJobAndTheNextStartFinishesIt) {
  TempDir dir;
  const std::string path = dir.file("c.db");
  std::string id;
  {
    catalogue::Catalogue catalogue(path);
    ScriptedRunner script;
    JobService service(catalogue, script.runner(), options());
    script.hold();
    service.start();
    id = service.submit({tiny_spec(1.0), false}, 0).job.id;
    ASSERT_TRUE(script.wait_started(1));
    service.stop();
    EXPECT_EQ(service.get(id).state, JobState::queued);  // not CANCELLED
  }
  catalogue::Catalogue catalogue(path);
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  service.start();
  EXPECT_TRUE(eventually([&] { return finished(service, id); }));
  const Job job = service.get(id);
  EXPECT_EQ(job.state, JobState::succeeded);
  EXPECT_EQ(job.attempts, 2u);
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerJobService, StartRequeuesJobsACrashedDaemonLeftRunning) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  const auto id = service.submit({tiny_spec(1.0), false}, 0).job.id;
  ASSERT_TRUE(catalogue.claim_next());  // as if a previous daemon had started it and died
  ASSERT_EQ(service.get(id).state, JobState::running);
  service.start();
  EXPECT_TRUE(eventually([&] { return finished(service, id); }));
  EXPECT_EQ(service.get(id).state, JobState::succeeded);
  bool requeued = false;
  for (const auto& event : catalogue.events(id))
    requeued |= event.from == JobState::running && event.to == JobState::queued;
  EXPECT_TRUE(requeued);
}

TEST(ServerJobService, SweepExpandsTheGridAllOrNothing) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  SweepAxes axes;
  axes.velocity_mps = {1.0, 2.0, 3.0};
  axes.projectile_radius_m = {0.012, 0.015};
  const auto sweep = service.submit_sweep({tiny_spec(), false}, axes, 0, "{}");
  ASSERT_EQ(sweep.jobs.size(), 6u);
  for (const auto& submitted : sweep.jobs) EXPECT_EQ(submitted.job.sweep_id, sweep.sweep_id);
  EXPECT_EQ(sweep.jobs[1].job.spec.projectile.radius_m, 0.015);
  EXPECT_EQ(sweep.jobs[2].job.spec.velocity_mps, 2.0);
  EXPECT_EQ(catalogue.list_jobs({{}, sweep.sweep_id, 0, ""}).jobs.size(), 6u);

  axes.velocity_mps = {4.0, -1.0};  // the second point is invalid: nothing of this sweep is written
  try {
    service.submit_sweep({tiny_spec(), false}, axes, 0, "{}");
    FAIL() << "a sweep with a negative velocity was accepted";
  } catch (const SpecError& error) {
    EXPECT_EQ(error.field(), "velocity_mps");
    EXPECT_NE(std::string(error.what()).find("sweep point 2"), std::string::npos);
  }
  EXPECT_EQ(catalogue.count_jobs(JobState::queued), 6u);
}

// The daemon reads each sweep axis from the SweepGrid field named in kSweepAxes: the two must be
// the same set, or a new grid field would be silently ignored (or an axis never filled).
TEST(ServerJobService, EverySweepGridFieldIsASweepAxisAndBack) {
  const auto* grid = v1::SweepGrid::descriptor();
  ASSERT_EQ(std::size_t(grid->field_count()), std::size(kSweepAxes));
  for (const SweepAxis& axis : kSweepAxes) {
    const auto* field = grid->FindFieldByName(axis.grid_field);
    ASSERT_NE(field, nullptr) << axis.grid_field;
    EXPECT_TRUE(field->is_repeated()) << axis.grid_field;
    EXPECT_EQ(field->cpp_type(), google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE)
        << axis.grid_field;
  }
}

// The end time is resolved once, at submission: an unset one is the core's automatic cap, and a
// listing shows it before the run has reported any progress.
TEST(ServerJobService, AJobCarriesTheEndTimeResolvedAtSubmission) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  ScriptedRunner script;
  JobService service(catalogue, script.runner(), options());
  CollisionSpec spec = tiny_spec();
  spec.end_time_s.reset();
  const double cap = end_time_cap_s(spec);
  const auto automatic = service.submit({spec, false}, 0);
  EXPECT_DOUBLE_EQ(automatic.job.end_time_s, cap);
  EXPECT_GT(cap, 0);
  spec.end_time_s = 0.004;
  const auto fixed = service.submit({spec, false}, 0);
  EXPECT_DOUBLE_EQ(fixed.job.end_time_s, 0.004);
  EXPECT_DOUBLE_EQ(service.get(automatic.job.id).end_time_s, cap);
}

}  // namespace
}  // namespace fourpop::server
