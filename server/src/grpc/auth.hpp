#pragma once
// Bearer-token authentication of fourpopd's API (TOOLCHAIN.md, gRPC behaviour in 1.51).
//
// Over plain loopback the handlers check the "authorization: Bearer <token>" metadata themselves
// (an AuthMetadataProcessor on InsecureServerCredentials aborts the process). Over TLS a
// BearerTokenProcessor checks it before any handler runs. The health service needs no token
// either way, so a liveness probe carries no secret.
#include <grpcpp/grpcpp.h>
#include <grpcpp/security/auth_metadata_processor.h>

#include <optional>
#include <string>
#include <string_view>

namespace fourpop::server {

// Compares in time independent of where the strings differ (only of their lengths).
bool constant_time_equal(std::string_view a, std::string_view b);

// Reads the token from the first line of a file (surrounding whitespace stripped); throws
// std::runtime_error when the file cannot be read or holds no token. The token is never logged.
std::string read_token_file(const std::string& path);

class TokenCheck {
 public:
  explicit TokenCheck(std::optional<std::string> token) : token_(std::move(token)) {}
  bool enabled() const { return token_.has_value(); }
  // True when no token is configured or the metadata value is "Bearer <token>".
  bool accepts(std::string_view authorization) const;
  // OK or UNAUTHENTICATED for a call's client metadata.
  grpc::Status check(const grpc::ServerContext& context) const;

 private:
  std::optional<std::string> token_;
};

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

// True for "127.0.0.1:P", "[::1]:P", "localhost:P" (and other 127/8 addresses).
bool is_loopback_address(const std::string& listen);

}  // namespace fourpop::server
