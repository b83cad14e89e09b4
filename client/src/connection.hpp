#pragma once
// How the CLI reaches fourpopd: address, credentials, token and per-call deadlines.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>

#include "exit_codes.hpp"
#include "fourpop/v1/service.grpc.pb.h"

namespace fourpop::client {

inline constexpr const char* kDefaultServer = "127.0.0.1:50051";

struct ConnectionOptions {
  std::string server = kDefaultServer;  // host:port ($FOURPOP_SERVER)
  std::string token;                    // bearer token ($FOURPOP_TOKEN); never logged
  std::string token_file;               // file whose first line is the token
  bool tls = false;
  std::string ca_cert;      // PEM file of the roots to trust with --tls
  double timeout_s = 10.0;  // deadline of every unary call, s
};

// The token to send: --token / $FOURPOP_TOKEN, else the first line of --token-file (trimmed).
// Throws CommandError(usage) for an unreadable file and for a token gRPC metadata cannot carry
// (fourpop/api/bearer_token.hpp: printable ASCII, at most 4096 bytes); the message names where
// the token came from and what is wrong with it, never the token.
std::string resolve_token(const ConnectionOptions& options);

// Reads a whole file; throws CommandError(usage) naming the file when it cannot.
std::string read_file_or_throw(const std::string& path, const std::string& what);

class Connection {
 public:
  explicit Connection(ConnectionOptions options);

  const std::string& server() const noexcept { return options_.server; }
  v1::CollisionService::Stub& stub() { return *stub_; }
  const std::shared_ptr<grpc::Channel>& channel() const noexcept { return channel_; }

  // A context carrying the bearer token and, for unary calls, the --timeout deadline.
  // Streams (watch) pass with_deadline = false: they last as long as the job.
  std::unique_ptr<grpc::ClientContext> context(bool with_deadline = true) const;

  // Throws CommandError with the mapped exit code and a message naming what failed; a server
  // that cannot be reached is reported as "cannot reach fourpopd at ADDR: ...".
  void check(const grpc::Status& status, const std::string& action) const;

 private:
  ConnectionOptions options_;
  std::string token_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::CollisionService::Stub> stub_;
};

// The message a failed status turns into (exposed for tests).
std::string describe_status(const grpc::Status& status, const std::string& server,
                            const std::string& action, double timeout_s);

}  // namespace fourpop::client
