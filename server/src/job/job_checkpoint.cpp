#include "job/job_checkpoint.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <utility>

#include "fourpop/io/checkpoint.hpp"

namespace fourpop::server {

std::string job_checkpoint_path(const std::string& data_dir, double interval_s,
                                const std::string& job_id) {
  if (data_dir.empty() || !(interval_s > 0)) return {};
  return (std::filesystem::path(data_dir) / "checkpoints" / (job_id + ".ckpt")).string();
}

void prepare_job_checkpoints(const std::string& data_dir, double interval_s) {
  const std::string probe = job_checkpoint_path(data_dir, interval_s, "probe");
  if (probe.empty()) return;
  const std::filesystem::path directory = std::filesystem::path(probe).parent_path();
  std::filesystem::create_directories(directory);
  spdlog::info("checkpoints every {} s under {}", interval_s, directory.string());
}

JobCheckpoint::JobCheckpoint(const std::string& data_dir, double interval_s,
                             const std::string& job_id, const std::atomic<bool>* on_stop,
                             std::function<void(const std::string&)> note) {
  options_.path = job_checkpoint_path(data_dir, interval_s, job_id);
  if (options_.path.empty()) return;
  options_.interval_s = interval_s;
  options_.stop_requested = on_stop;
  options_.on_event = [job_id, note = std::move(note)](const CheckpointEvent& e) {
    using Kind = CheckpointEvent::Kind;
    if (e.kind == Kind::refused || e.kind == Kind::write_failed)
      spdlog::warn("job {}: {}", job_id, e.message);
    else if (e.kind == Kind::resumed)
      spdlog::info("job {}: {}", job_id, e.message);
    else
      spdlog::debug("job {}: {}", job_id, e.message);
    if (e.kind != Kind::refused && e.kind != Kind::resumed) return;
    note(e.message);
  };
}

JobCheckpoint::~JobCheckpoint() {
  if (!keep_ && !options_.path.empty()) remove_checkpoint(options_.path);
}

}  // namespace fourpop::server
