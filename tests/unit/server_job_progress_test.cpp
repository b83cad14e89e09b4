// Progress rows are throttled while a job runs, so a finished job used to keep
// whatever step was stored last (a 153-step job showed step 0 or 1). Now a SUCCEEDED job stores
// its outcome's step count and a FAILED job the last step its run reported.
#include <gtest/gtest.h>

#include "catalogue/catalogue.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/error.hpp"
#include "job/job_service.hpp"
#include "support/fixtures.hpp"

namespace fourpop::server {
namespace {

using namespace std::chrono_literals;
using testing::eventually;
using testing::TempDir;
using testing::tiny_spec;

// Reports steps 1..153 (all but the first fall inside the one-hour progress interval), then
// succeeds with 153 steps, or fails at step 77 when the speed is 13 m/s.
CollisionRunner stepping_runner() {
  return [](const CollisionSpec& spec, const ProgressCallback& progress, std::stop_token,
            const CheckpointOptions&) {
    const std::uint64_t last = spec.velocity_mps == 13.0 ? 77 : 153;
    const double end = spec.end_time_s.value_or(1.0);
    for (std::uint64_t step = 1; step <= last; ++step)
      progress(SimulationProgress{end * double(step) / 153.0, end, step, 560, 1.0, "contact"});
    if (spec.velocity_mps == 13.0) throw SimulationError("time step collapsed");
    Outcome outcome = testing::stand_in_outcome(spec);
    outcome.diagnostics.steps = 153;
    return outcome;
  };
}

JobServiceOptions slow_progress_options() {
  JobServiceOptions o;
  o.workers = 1;
  o.threads_per_job = 1;
  o.max_particles = 100'000;
  o.max_queued = 10;
  o.progress_interval = 1h;
  return o;
}

TEST(ServerJobProgress, AFinishedJobStoresItsLastStep) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  JobService service(catalogue, stepping_runner(), slow_progress_options());
  service.start();
  const auto succeeded = service.submit({tiny_spec(3.0), false}, 1).job.id;
  const auto failed = service.submit({tiny_spec(13.0), false}, 0).job.id;
  ASSERT_TRUE(eventually([&] {
    return is_finished(service.get(succeeded).state) && is_finished(service.get(failed).state);
  }));
  service.stop();
  const Job ok = catalogue.get_job(succeeded);
  EXPECT_EQ(ok.state, JobState::succeeded);
  EXPECT_EQ(ok.progress.step, 153u);
  const Job bad = catalogue.get_job(failed);
  EXPECT_EQ(bad.state, JobState::failed);
  EXPECT_EQ(bad.progress.step, 77u);
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerJobProgress, RecordSuccessStoresTheOutcomesStepCount) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  const CollisionSpec spec = tiny_spec(2.0);
  catalogue.submit({server::new_job_record("job-a", spec, 0)}, "v-test", 10);
  ASSERT_TRUE(catalogue.claim_next());
  catalogue.record_progress("job-a", JobProgress{0.001, 0.002, 3, 560, 1.0, "contact"});
  v1::Outcome outcome = api::to_proto(testing::stand_in_outcome(spec));
  outcome.mutable_diagnostics()->set_steps(153);
  catalogue.record_success("job-a", outcome);
  EXPECT_EQ(catalogue.get_job("job-a").progress.step, 153u);
}

}  // namespace
}  // namespace fourpop::server
