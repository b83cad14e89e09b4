#pragma once
// What Slurm says about fourpopd's batch jobs (docs/deploy.md, "Running the jobs on a Slurm
// cluster"): the parser of `squeue --noheader --format=%i|%T|%r` and of
// `sacct --parsable2 --noheader --format=JobIDRaw,State,Reason` (the same three fields, '|'
// between them), and what each Slurm job state means for a fourpop job. Pure functions: the
// executor (job/slurm_executor.cpp) runs the commands, the unit tests feed recorded output.
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fourpop::server {

// One batch job as Slurm reports it.
struct SlurmJobStatus {
  std::string state;   // the base state, upper case: "PENDING", "RUNNING", "CANCELLED", ...
  std::string reason;  // squeue's or sacct's reason ("Priority", "None"), may be empty
};

// A line the parser cannot read: names the line (1-based), the field and what was expected.
class SlurmOutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Lines "ID|STATE|REASON" (REASON optional), one per job; blank lines are skipped, and so are
// sacct's job steps ("123.batch", "123.0"). An array task ("123_4") or heterogeneous component
// ("123+0") is refused: fourpopd submits neither. sacct's "CANCELLED by 0" counts as CANCELLED.
// A job listed twice keeps its last line. Throws SlurmOutputError for a malformed line (no '|',
// an empty or non-numeric id, an empty or unknown state).
std::map<std::string, SlurmJobStatus> parse_slurm_job_states(std::string_view output);

// What a Slurm state means for the fourpop job behind it.
enum class SlurmPhase {
  waiting,   // PENDING, REQUEUED, REQUEUE_HOLD, REQUEUE_FED, CONFIGURING, RESIZING, SUSPENDED,
             // STOPPED, SIGNALING, STAGE_OUT: not running yet, or held; wait
  running,   // RUNNING, COMPLETING: the run is on a node
  finished,  // COMPLETED, FAILED, OUT_OF_MEMORY, CANCELLED: the batch script ended (its result
             // file in the spool says how the run ended; without one it was killed)
  lost,      // NODE_FAIL, PREEMPTED, BOOT_FAIL, DEADLINE, TIMEOUT: the run was taken away by
             // the cluster, not ended by itself: resubmitted from its checkpoint (bounded)
};

// The phase of a base state as parse_slurm_job_states returns it; throws SlurmOutputError
// naming the state and the known ones for any other.
SlurmPhase slurm_phase(std::string_view state);

// The states slurm_phase knows, for messages: "BOOT_FAIL, CANCELLED, ...".
std::string known_slurm_states();

// The id sbatch --parsable prints: "123" or "123;cluster". Throws SlurmOutputError for
// anything else (empty, not a number), quoting what sbatch printed.
std::string parse_sbatch_job_id(std::string_view output);

}  // namespace fourpop::server
