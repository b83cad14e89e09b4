#pragma once
// The CLI's exit codes (docs/design.md §6) and how gRPC statuses and CLI11 parse errors map onto
// them.
#include <grpcpp/support/status.h>

#include <stdexcept>
#include <string>

namespace fourpop::client {

enum class ExitCode : int {
  ok = 0,
  failure = 1,
  usage = 2,  // bad command line or invalid spec
  not_found = 3,
  unauthenticated = 4,  // missing or wrong token, or permission denied
  unavailable = 5,      // the server cannot be reached or did not answer in time
  cancelled = 6,        // the job was cancelled, or the user interrupted the command
  checkpointed = 7,     // `run --checkpoint` was interrupted and wrote its checkpoint: resumable
};

inline int as_int(ExitCode code) {
  return static_cast<int>(code);
}

// INVALID_ARGUMENT is the daemon refusing a spec or a request: a usage error like a bad flag.
ExitCode exit_code_for(grpc::StatusCode code);

// CLI11's --help/--version "errors" carry exit code 0 and stay 0; every real parse error
// (CLI11 codes 100-120, e.g. 105 RequiredError, 106 ExtrasError) becomes 2.
ExitCode exit_code_for_parse_error(int cli11_exit_code);

// A command's failure with the exit code it must produce; `what()` is the message for stderr.
class CommandError : public std::runtime_error {
 public:
  CommandError(ExitCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ExitCode code() const noexcept { return code_; }

 private:
  ExitCode code_;
};

}  // namespace fourpop::client
