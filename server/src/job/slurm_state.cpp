#include "job/slurm_state.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

namespace fourpop::server {
namespace {

struct StatePhase {
  std::string_view state;
  SlurmPhase phase;
};

// Slurm 22.05's job states (squeue(1), "JOB STATE CODES"), sorted by name.
constexpr std::array kStates{
    StatePhase{"BOOT_FAIL", SlurmPhase::lost},
    StatePhase{"CANCELLED", SlurmPhase::finished},
    StatePhase{"COMPLETED", SlurmPhase::finished},
    StatePhase{"COMPLETING", SlurmPhase::running},
    StatePhase{"CONFIGURING", SlurmPhase::waiting},
    StatePhase{"DEADLINE", SlurmPhase::lost},
    StatePhase{"FAILED", SlurmPhase::finished},
    StatePhase{"NODE_FAIL", SlurmPhase::lost},
    StatePhase{"OUT_OF_MEMORY", SlurmPhase::finished},
    StatePhase{"PENDING", SlurmPhase::waiting},
    StatePhase{"PREEMPTED", SlurmPhase::lost},
    StatePhase{"REQUEUED", SlurmPhase::waiting},
    StatePhase{"REQUEUE_FED", SlurmPhase::waiting},
    StatePhase{"REQUEUE_HOLD", SlurmPhase::waiting},
    StatePhase{"RESIZING", SlurmPhase::waiting},
    StatePhase{"REVOKED", SlurmPhase::lost},
    StatePhase{"RUNNING", SlurmPhase::running},
    StatePhase{"SIGNALING", SlurmPhase::waiting},
    StatePhase{"SPECIAL_EXIT", SlurmPhase::waiting},
    StatePhase{"STAGE_OUT", SlurmPhase::running},
    StatePhase{"STOPPED", SlurmPhase::waiting},
    StatePhase{"SUSPENDED", SlurmPhase::waiting},
    StatePhase{"TIMEOUT", SlurmPhase::lost},
};

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
    text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    text.remove_suffix(1);
  return text;
}

bool all_digits(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c));
  });
}

// At most 80 characters of what Slurm printed, for a message.
std::string quoted(std::string_view text) {
  std::string shown(text.substr(0, 80));
  if (text.size() > 80) shown += "...";
  return "'" + shown + "'";
}

const StatePhase* find_state(std::string_view state) {
  const auto found = std::find_if(kStates.begin(), kStates.end(),
                                  [&](const StatePhase& s) { return s.state == state; });
  return found == kStates.end() ? nullptr : &*found;
}

}  // namespace

std::string known_slurm_states() {
  std::string names;
  for (const StatePhase& s : kStates) (names += names.empty() ? "" : ", ") += s.state;
  return names;
}

SlurmPhase slurm_phase(std::string_view state) {
  if (const StatePhase* found = find_state(state)) return found->phase;
  throw SlurmOutputError("Slurm job state " + quoted(state) + " is not one of " +
                         known_slurm_states());
}

std::map<std::string, SlurmJobStatus> parse_slurm_job_states(std::string_view output) {
  std::map<std::string, SlurmJobStatus> jobs;
  std::size_t number = 0;
  while (!output.empty()) {
    const std::size_t end = output.find('\n');
    const std::string_view line = trim(output.substr(0, end));
    output.remove_prefix(end == std::string_view::npos ? output.size() : end + 1);
    ++number;
    if (line.empty()) continue;
    const auto where = [&](const char* field) {
      return "Slurm output line " + std::to_string(number) + " (" + quoted(line) + "), " + field;
    };
    const std::size_t bar = line.find('|');
    if (bar == std::string_view::npos)
      throw SlurmOutputError(where("the whole line") + ": expected ID|STATE|REASON");
    const std::string_view id = trim(line.substr(0, bar));
    std::string_view rest = line.substr(bar + 1);
    const std::size_t second = rest.find('|');
    std::string_view state = trim(rest.substr(0, second));
    const std::string_view reason =
        second == std::string_view::npos ? std::string_view() : trim(rest.substr(second + 1));
    if (id.find('.') != std::string_view::npos && all_digits(id.substr(0, id.find('.'))))
      continue;  // a job step of sacct: the batch job's own line says it all
    if (!all_digits(id))
      throw SlurmOutputError(where("the job id") + ": expected a number (fourpopd submits no " +
                             "array or heterogeneous jobs)");
    // sacct: "CANCELLED by 1000"; squeue --format=%T is the bare name.
    state = state.substr(0, state.find(' '));
    if (state.empty()) throw SlurmOutputError(where("the state") + ": it is empty");
    if (!find_state(state))
      throw SlurmOutputError(where("the state") + ": " + quoted(state) + " is not one of " +
                             known_slurm_states());
    jobs[std::string(id)] = {std::string(state), std::string(reason)};
  }
  return jobs;
}

std::string parse_sbatch_job_id(std::string_view output) {
  const std::string_view text = trim(output);
  const std::string_view id = text.substr(0, text.find(';'));
  if (!all_digits(id))
    throw SlurmOutputError("sbatch --parsable printed " + quoted(text) +
                           ", not a job id (expected ID or ID;CLUSTER)");
  return std::string(id);
}

}  // namespace fourpop::server
