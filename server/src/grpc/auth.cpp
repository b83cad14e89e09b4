#include "grpc/auth.hpp"

#include <grpc/grpc_security_constants.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <stdexcept>

#include "fourpop/api/bearer_token.hpp"

namespace fourpop::server {
namespace {
constexpr std::string_view kBearer = "Bearer ";
constexpr std::string_view kHealthPrefix = "/grpc.health.v1.Health/";
}  // namespace

bool constant_time_equal(std::string_view a, std::string_view b) {
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    difference |= static_cast<unsigned char>(x ^ y);
  }
  return difference == 0;
}

std::string read_token_file(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read the auth token file " + path);
  std::string line;
  std::getline(file, line);
  const auto first = line.find_first_not_of(" \t\r\n");
  const auto last = line.find_last_not_of(" \t\r\n");
  if (first == std::string::npos)
    throw std::runtime_error("the auth token file " + path + " is empty");
  std::string token = line.substr(first, last - first + 1);
  // A token clients could not send (their gRPC aborts on such metadata) would lock every
  // client out; refuse it at start, naming the problem and never the token.
  if (const auto problem = api::bearer_token_problem(token))
    throw InvalidTokenError("--auth-token-file " + path + ": " + *problem);
  return token;
}

std::string printable_for_log(std::string_view text, std::size_t limit) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < limit; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += c < 0x20 || c == 0x7f || c >= 0x80 ? '?' : static_cast<char>(c);
  }
  if (text.size() > limit) out += "...";
  return out;
}

AuthRefusalLog::AuthRefusalLog(std::size_t burst, Clock::duration window, Sink sink)
    : burst_(burst), window_(window), sink_(std::move(sink)) {
  if (!sink_) sink_ = [](const std::string& line) { spdlog::warn("{}", line); };
}

void AuthRefusalLog::refused(std::string_view peer, std::string_view method,
                             std::string_view reason, Clock::time_point now) {
  std::string summary, line;
  {
    std::lock_guard lock(mutex_);
    ++total_;
    if (logged_in_window_ == 0 || now - window_start_ >= window_) {
      if (suppressed_ > 0)
        summary =
            "authentication refused " + std::to_string(suppressed_) +
            " more times (not logged one by one: at most " + std::to_string(burst_) +
            " lines per " +
            std::to_string(std::chrono::duration_cast<std::chrono::seconds>(window_).count()) +
            " s)";
      window_start_ = now;
      logged_in_window_ = 0;
      suppressed_ = 0;
    }
    if (logged_in_window_ < burst_) {
      ++logged_in_window_;
      line = "authentication refused: peer " + printable_for_log(peer) + ", method " +
             printable_for_log(method) + ": " + std::string(reason);
    } else {
      ++suppressed_;
    }
  }
  if (!summary.empty()) sink_(summary);
  if (!line.empty()) sink_(line);
}

std::uint64_t AuthRefusalLog::total() const {
  std::lock_guard lock(mutex_);
  return total_;
}

const char* describe(AuthRefusal refusal) {
  switch (refusal) {
    case AuthRefusal::missing:
      return "no 'authorization' metadata";
    case AuthRefusal::not_bearer:
      return "'authorization' metadata is not 'Bearer <token>'";
    case AuthRefusal::wrong_token:
      return "the bearer token is not accepted";
  }
  return "refused";
}

bool TokenCheck::accepts(std::string_view authorization) const {
  if (!token_) return true;
  if (authorization.substr(0, kBearer.size()) != kBearer) return false;
  return constant_time_equal(authorization.substr(kBearer.size()), *token_);
}

std::optional<AuthRefusal> TokenCheck::refusal(
    const std::multimap<grpc::string_ref, grpc::string_ref>& metadata) const {
  if (!token_) return std::nullopt;
  std::optional<AuthRefusal> why = AuthRefusal::missing;
  const auto values = metadata.equal_range("authorization");
  for (auto it = values.first; it != values.second; ++it) {
    const std::string_view value(it->second.data(), it->second.size());
    if (accepts(value)) return std::nullopt;
    why = value.substr(0, kBearer.size()) == kBearer ? AuthRefusal::wrong_token
          : why == AuthRefusal::wrong_token          ? why
                                                     : AuthRefusal::not_bearer;
  }
  return why;
}

grpc::Status TokenCheck::check(const grpc::ServerContext& context, std::string_view method) const {
  if (!token_) return grpc::Status::OK;
  return check_call(context, std::string("/fourpop.v1.CollisionService/") + std::string(method));
}

grpc::Status TokenCheck::check_call(const grpc::ServerContext& context,
                                    std::string_view full_method) const {
  if (!token_) return grpc::Status::OK;
  const auto why = refusal(context.client_metadata());
  if (!why) return grpc::Status::OK;
  log_->refused(context.peer(), full_method, describe(*why));
  return {grpc::StatusCode::UNAUTHENTICATED,
          *why == AuthRefusal::missing
              ? "this server needs 'authorization: Bearer <token>' metadata"
              : "the bearer token is not accepted"};
}

grpc::Status BearerTokenProcessor::Process(const InputMetadata& auth_metadata,
                                           grpc::AuthContext* context, OutputMetadata*,
                                           OutputMetadata*) {
  const auto path = auth_metadata.find(":path");
  const std::string_view method = path == auth_metadata.end()
                                      ? std::string_view("(no :path)")
                                      : std::string_view(path->second.data(), path->second.size());
  if (method.substr(0, kHealthPrefix.size()) == kHealthPrefix) return grpc::Status::OK;
  const auto why = check_.refusal(auth_metadata);
  if (!why) {
    context->AddProperty("fourpop_auth", "bearer");
    return grpc::Status::OK;
  }
  // The processor sees no socket; the peer address is whatever the auth context names.
  std::string peer = "(TLS peer)";
  for (const char* property : {GRPC_PEER_IP_PROPERTY_NAME, GRPC_X509_CN_PROPERTY_NAME}) {
    const auto values = context->FindPropertyValues(property);
    if (!values.empty()) {
      peer =
          std::string(property) + "=" + std::string(values.front().data(), values.front().size());
      break;
    }
  }
  check_.log().refused(peer, method, describe(*why));
  return {grpc::StatusCode::UNAUTHENTICATED, "a valid bearer token is required"};
}

}  // namespace fourpop::server
