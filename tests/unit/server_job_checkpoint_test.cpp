// The job service's checkpoints (job/job_checkpoint.hpp, docs/deploy.md "Checkpoints") with an
// injected runner: the path and interval a job's run gets, its events in the catalogue, a
// checkpoint on stop and a requeue that keeps the file, its removal once the outcome is stored.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fourpop/error.hpp"
#include "job/job_checkpoint.hpp"
#include "job/job_service.hpp"
#include "support/fixtures.hpp"

namespace fourpop::server {
namespace {

using namespace std::chrono_literals;
using testing::eventually;
using testing::TempDir;
using testing::tiny_spec;

// A job's checkpoint (docs/deploy.md, "Checkpoints"): the runner gets
// <data_dir>/checkpoints/<id>.ckpt and the interval; its refused/resumed events become RUNNING ->
// RUNNING events; a stop asks it to checkpoint, and a Checkpointed run is requeued with the file
// kept; the next run gets the same path, and the file goes once the outcome is stored. No data_dir:
// no checkpoint.
TEST(ServerJobCheckpoint, AJobCheckpointsOnStopResumesAndLosesItsCheckpointOnSuccess) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  std::mutex mutex;
  std::vector<std::string> paths;
  std::atomic<bool> finish{false}, started{false};
  const CollisionRunner runner = [&](const CollisionSpec& spec, const ProgressCallback&,
                                     std::stop_token stop, const CheckpointOptions& c) -> Outcome {
    {
      std::lock_guard lock(mutex);
      paths.push_back(c.path);
    }
    EXPECT_EQ(c.interval_s, 30.0);
    if (c.on_event) c.on_event({CheckpointEvent::Kind::refused, "checkpoint X refused: a test"});
    std::ofstream(c.path) << "state";
    started = true;
    while (!finish) {
      if (stop.stop_requested()) {
        if (c.stop_requested && c.stop_requested->load()) throw Checkpointed(c.path, 7, 0.001, "");
        throw Cancelled();
      }
      std::this_thread::sleep_for(2ms);
    }
    return testing::stand_in_outcome(spec);
  };
  JobServiceOptions o;
  o.progress_interval = 20ms;
  o.data_dir = dir.file("data");
  o.checkpoint_interval_s = 30;
  std::string id;
  {
    JobService service(catalogue, runner, o);
    service.start();
    id = service.submit({tiny_spec(), false}, 0).job.id;
    ASSERT_TRUE(eventually([&] { return started.load(); }));
    service.stop();
  }
  const std::string path = dir.file("data") + "/checkpoints/" + id + ".ckpt";
  EXPECT_EQ(catalogue.get_job(id).state, JobState::queued);
  EXPECT_TRUE(std::filesystem::exists(path));
  finish = true;
  {
    JobService service(catalogue, runner, o);
    service.start();
    ASSERT_TRUE(eventually([&] { return is_finished(service.get(id).state); }));
    EXPECT_EQ(service.get(id).state, JobState::succeeded);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(paths, (std::vector<std::string>{path, path}));
  int notes = 0, requeues = 0;
  for (const JobEvent& e : catalogue.events(id)) {
    notes += e.from == JobState::running && e.to == JobState::running &&
             e.reason == "checkpoint X refused: a test";
    requeues += e.to == JobState::queued &&
                e.reason.find("checkpoint at step 7 to resume from") != std::string::npos;
  }
  EXPECT_EQ(notes, 2);
  EXPECT_EQ(requeues, 1);
  EXPECT_TRUE(catalogue.check_integrity().ok());

  EXPECT_EQ(job_checkpoint_path("", 30, id), "");
  EXPECT_EQ(job_checkpoint_path(dir.file("data"), 0, id), "");
}

}  // namespace
}  // namespace fourpop::server
