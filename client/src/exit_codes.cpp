#include "exit_codes.hpp"

namespace fourpop::client {

ExitCode exit_code_for(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return ExitCode::ok;
    case grpc::StatusCode::INVALID_ARGUMENT:
      return ExitCode::usage;
    case grpc::StatusCode::NOT_FOUND:
      return ExitCode::not_found;
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
      return ExitCode::unauthenticated;
    // A deadline that expires means the daemon did not answer: to the user it is unavailable.
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return ExitCode::unavailable;
    case grpc::StatusCode::CANCELLED:
      return ExitCode::cancelled;
    default:
      return ExitCode::failure;
  }
}

ExitCode exit_code_for_parse_error(int cli11_exit_code) {
  return cli11_exit_code == 0 ? ExitCode::ok : ExitCode::usage;
}

}  // namespace fourpop::client
