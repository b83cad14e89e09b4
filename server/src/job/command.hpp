#pragma once
// Running an external command (sbatch, squeue, scancel for the Slurm executor,
// job/slurm_executor.hpp) with its output captured and a time limit: posix_spawnp, so a
// multithreaded daemon forks nothing it must clean up, stdin from /dev/null, the signal mask
// cleared (fourpopd blocks SIGTERM/SIGINT in every thread; the command must not inherit that).
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace fourpop::server {

struct CommandResult {
  int exit_code =
      -1;  // the exit status, 128 + N after signal N, -1 when it was killed at the limit
  bool timed_out = false;
  std::string out, err;  // each at most 1 MiB (the rest is read and dropped)
};

// The command could not be started at all (not on PATH, not executable): names it and why.
class CommandUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs argv (argv[0] looked up on PATH) to its end, or kills it after `limit`. Throws
// CommandUnavailable when it cannot be started.
CommandResult run_command(const std::vector<std::string>& argv, std::chrono::milliseconds limit);

// "sbatch --parsable ..." for messages: argv joined by spaces, at most 200 characters.
std::string command_text(const std::vector<std::string>& argv);

}  // namespace fourpop::server
