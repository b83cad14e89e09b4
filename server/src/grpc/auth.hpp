#pragma once
// Bearer-token authentication of fourpopd's API (docs/toolchain.md, gRPC behaviour in 1.51).
//
// Over plain loopback the handlers check the "authorization: Bearer <token>" metadata themselves
// (an AuthMetadataProcessor on InsecureServerCredentials aborts the process). Over TLS a
// BearerTokenProcessor checks it before any handler runs. The health service needs no token
// either way, so a liveness probe carries no secret; reflection needs it like the API
// (grpc/reflection_service.hpp).
#include <grpcpp/grpcpp.h>
#include <grpcpp/security/auth_metadata_processor.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fourpop::server {

// Compares in time independent of where the strings differ (only of their lengths).
bool constant_time_equal(std::string_view a, std::string_view b);

// A token that gRPC metadata cannot carry (fourpop/api/bearer_token.hpp): a usage error, which
// fourpopd answers with exit 2, unlike a missing or unreadable file (a refused start, exit 1).
// The message names the file and the problem, never the token.
class InvalidTokenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads the token from the first line of a file (surrounding whitespace stripped); throws
// std::runtime_error when the file cannot be read or holds no token, InvalidTokenError when the
// token holds a byte outside printable ASCII or is too long. The token is never logged.
std::string read_token_file(const std::string& path);

// The audit trail of refused authentication: one warning per refusal with the peer
// address, the method and the reason, never the token. Rate-limited so that a client hammering
// the port cannot flood the log: at most `burst` lines per `window`; the refusals beyond that are
// counted and reported in one line when the next refusal after the window arrives.
class AuthRefusalLog {
 public:
  using Clock = std::chrono::steady_clock;
  using Sink = std::function<void(const std::string&)>;  // default: spdlog::warn
  explicit AuthRefusalLog(std::size_t burst = 20, Clock::duration window = std::chrono::seconds(60),
                          Sink sink = {});
  void refused(std::string_view peer, std::string_view method, std::string_view reason,
               Clock::time_point now = Clock::now());
  std::uint64_t total() const;  // refusals seen, logged or not

 private:
  const std::size_t burst_;
  const Clock::duration window_;
  Sink sink_;
  mutable std::mutex mutex_;
  Clock::time_point window_start_{};
  std::size_t logged_in_window_ = 0;
  std::uint64_t suppressed_ = 0;
  std::uint64_t total_ = 0;
};

// Why a call's authorization is refused, or nullopt when it is accepted. Never holds the token.
enum class AuthRefusal { missing, not_bearer, wrong_token };
const char* describe(AuthRefusal refusal);

class TokenCheck {
 public:
  explicit TokenCheck(std::optional<std::string> token,
                      std::shared_ptr<AuthRefusalLog> log = std::make_shared<AuthRefusalLog>())
      : token_(std::move(token)), log_(std::move(log)) {}
  bool enabled() const { return token_.has_value(); }
  // True when no token is configured or the metadata value is "Bearer <token>".
  bool accepts(std::string_view authorization) const;
  // nullopt, or why a call's metadata (all its "authorization" entries) is refused.
  std::optional<AuthRefusal> refusal(
      const std::multimap<grpc::string_ref, grpc::string_ref>& metadata) const;
  // OK or UNAUTHENTICATED for a call's client metadata; a refusal is logged with the peer and
  // `method`.
  grpc::Status check(const grpc::ServerContext& context, std::string_view method) const;
  // The same for a call of any service, `full_method` as "/package.Service/Method".
  grpc::Status check_call(const grpc::ServerContext& context, std::string_view full_method) const;
  AuthRefusalLog& log() const { return *log_; }

 private:
  std::optional<std::string> token_;
  std::shared_ptr<AuthRefusalLog> log_;
};

// Peer and method strings come from the network: control characters become '?', and they are
// cut to `limit` bytes before they reach the log.
std::string printable_for_log(std::string_view text, std::size_t limit = 128);

class BearerTokenProcessor : public grpc::AuthMetadataProcessor {
 public:
  explicit BearerTokenProcessor(const TokenCheck& check) : check_(check) {}
  bool IsBlocking() const override { return false; }
  grpc::Status Process(const InputMetadata& auth_metadata, grpc::AuthContext* context,
                       OutputMetadata* consumed_auth_metadata,
                       OutputMetadata* response_metadata) override;

 private:
  const TokenCheck& check_;
};

}  // namespace fourpop::server
