#include "job/slurm_queue.hpp"

#include <spdlog/spdlog.h>

#include "job/command.hpp"

namespace fourpop::server {
namespace {

// At most the last 300 characters of a command's stderr, on one line.
std::string error_text(const CommandResult& result) {
  std::string text = result.err.empty() ? result.out : result.err;
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  if (text.size() > 300) text = "..." + text.substr(text.size() - 300);
  return text;
}

std::string failure(const std::vector<std::string>& argv, const CommandResult& result) {
  if (result.timed_out) return "'" + command_text(argv) + "' did not answer in time";
  return "'" + command_text(argv) + "' failed (exit " + std::to_string(result.exit_code) +
         "): " + error_text(result);
}

// sbatch's messages when the controller, not the job, is the problem (slurm/src/common/
// slurm_errno.c): the job is submitted again later rather than failed.
bool controller_unavailable(const CommandResult& result) {
  if (result.timed_out || result.exit_code < 0) return true;
  for (const char* transient :
       {"Unable to contact slurm controller", "Socket timed out", "Zero Bytes were transmitted",
        "Connection refused", "in standby mode", "Slurm temporarily unable",
        "Resource temporarily unavailable"})
    if (result.err.find(transient) != std::string::npos) return true;
  return false;
}

}  // namespace

SlurmQueue::SlurmQueue(std::chrono::milliseconds poll_interval,
                       std::chrono::milliseconds command_limit)
    : poll_interval_(poll_interval), command_limit_(command_limit) {}

void SlurmQueue::check_commands() {
  for (const char* command : {"sbatch", "squeue", "scancel"}) {
    const std::vector<std::string> argv{command, "--version"};
    CommandResult result;
    try {
      result = run_command(argv, command_limit_);
    } catch (const CommandUnavailable& error) {
      throw SlurmUnavailable(std::string("--executor slurm: ") + error.what());
    }
    if (result.exit_code != 0) throw SlurmUnavailable("--executor slurm: " + failure(argv, result));
  }
}

std::string SlurmQueue::submit(const std::vector<std::string>& argv) {
  CommandResult result;
  try {
    result = run_command(argv, command_limit_);
  } catch (const CommandUnavailable& error) {
    throw SlurmUnavailable(error.what());
  }
  if (result.exit_code != 0) {
    if (controller_unavailable(result)) throw SlurmUnavailable(failure(argv, result));
    throw SlurmRefused("sbatch refused the job: " + error_text(result));
  }
  try {
    return parse_sbatch_job_id(result.out);
  } catch (const SlurmOutputError& error) {
    // Submitted or not, nobody can tell from this: SlurmUnavailable keeps the job, and the next
    // try finds a batch job of its name before it submits again.
    throw SlurmUnavailable(error.what());
  }
}

std::optional<std::string> SlurmQueue::find_live(const std::string& name,
                                                 const std::string& except) {
  const std::vector<std::string> argv{"squeue", "--noheader", "--name=" + name,
                                      "--format=%i|%T|%r"};
  CommandResult result;
  try {
    result = run_command(argv, command_limit_);
  } catch (const CommandUnavailable& error) {
    throw SlurmUnavailable(error.what());
  }
  if (result.exit_code != 0) throw SlurmUnavailable(failure(argv, result));
  std::optional<std::string> live;
  try {
    for (const auto& [id, status] : parse_slurm_job_states(result.out))
      if (id != except &&
          (slurm_phase(status.state) == SlurmPhase::waiting || status.state == "RUNNING"))
        live = id;  // the last listed, should there be several
  } catch (const SlurmOutputError& error) {
    throw SlurmUnavailable(std::string("squeue: ") + error.what());
  }
  return live;
}

bool SlurmQueue::cancel(const std::string& slurm_job_id) {
  const std::vector<std::string> argv{"scancel", slurm_job_id};
  try {
    const CommandResult result = run_command(argv, command_limit_);
    if (result.exit_code == 0) return true;
    spdlog::warn("{}", failure(argv, result));
  } catch (const CommandUnavailable& error) {
    spdlog::warn("scancel {}: {}", slurm_job_id, error.what());
  }
  return false;
}

void SlurmQueue::follow(const std::string& slurm_job_id) {
  std::lock_guard lock(mutex_);
  if (followed_.insert(slurm_job_id).second) refreshed_at_.reset();  // ask about it at once
}

void SlurmQueue::unfollow(const std::string& slurm_job_id) {
  std::lock_guard lock(mutex_);
  followed_.erase(slurm_job_id);
  known_.erase(slurm_job_id);
}

void SlurmQueue::refresh() {
  std::string ids;
  for (const std::string& id : followed_) (ids += ids.empty() ? "" : ",") += id;
  refreshed_at_ = std::chrono::steady_clock::now();
  asked_ = followed_;
  known_.clear();
  last_error_.clear();
  if (ids.empty()) return;
  const std::vector<std::string> argv{"squeue", "--noheader", "--states=all", "--jobs=" + ids,
                                      "--format=%i|%T|%r"};
  CommandResult result;
  try {
    result = run_command(argv, command_limit_);
  } catch (const CommandUnavailable& error) {
    last_error_ = error.what();
    return;
  }
  // squeue exits 1 when none of the ids is known any more: not an error, all are unknown.
  if (result.exit_code != 0 && result.err.find("Invalid job id") == std::string::npos) {
    last_error_ = failure(argv, result);
    return;
  }
  try {
    if (result.exit_code == 0) known_ = parse_slurm_job_states(result.out);
  } catch (const SlurmOutputError& error) {
    last_error_ = std::string("squeue: ") + error.what();
  }
}

std::optional<SlurmJobStatus> SlurmQueue::ask_sacct(const std::string& slurm_job_id) {
  const std::vector<std::string> argv{"sacct", "--noheader", "--parsable2",
                                      "--jobs=" + slurm_job_id, "--format=JobIDRaw,State,Reason"};
  try {
    const CommandResult result = run_command(argv, command_limit_);
    if (result.exit_code != 0) return std::nullopt;  // accounting off: nothing more to learn
    const auto states = parse_slurm_job_states(result.out);
    const auto found = states.find(slurm_job_id);
    if (found != states.end()) return found->second;
  } catch (const std::exception& error) {
    spdlog::debug("sacct for batch job {}: {}", slurm_job_id, error.what());
  }
  return std::nullopt;
}

std::optional<SlurmJobStatus> SlurmQueue::status(const std::string& slurm_job_id) {
  {
    std::lock_guard lock(mutex_);
    followed_.insert(slurm_job_id);
    const auto now = std::chrono::steady_clock::now();
    if (!refreshed_at_ || now - *refreshed_at_ >= poll_interval_ || !asked_.count(slurm_job_id))
      refresh();
    if (!last_error_.empty()) throw SlurmUnavailable(last_error_);
    const auto found = known_.find(slurm_job_id);
    if (found != known_.end()) return found->second;
  }
  return ask_sacct(slurm_job_id);  // squeue forgets a job MinJobAge after its end
}

}  // namespace fourpop::server
