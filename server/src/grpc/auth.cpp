#include "grpc/auth.hpp"

#include <fstream>
#include <stdexcept>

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
  if (first == std::string::npos) throw std::runtime_error("the auth token file " + path + " is empty");
  return line.substr(first, last - first + 1);
}

bool TokenCheck::accepts(std::string_view authorization) const {
  if (!token_) return true;
  if (authorization.substr(0, kBearer.size()) != kBearer) return false;
  return constant_time_equal(authorization.substr(kBearer.size()), *token_);
}

grpc::Status TokenCheck::check(const grpc::ServerContext& context) const {
  if (!token_) return grpc::Status::OK;
  const auto& metadata = context.client_metadata();
  const auto range = metadata.equal_range("authorization");
  for (auto it = range.first; it != range.second; ++it)
    if (accepts(std::string_view(it->second.data(), it->second.size()))) return grpc::Status::OK;
  return {grpc::StatusCode::UNAUTHENTICATED,
          range.first == range.second ? "this server needs 'authorization: Bearer <token>' metadata"
                                      : "the bearer token is not accepted"};
}

grpc::Status BearerTokenProcessor::Process(const InputMetadata& auth_metadata,
                                           grpc::AuthContext* context, OutputMetadata*,
                                           OutputMetadata*) {
  const auto path = auth_metadata.find(":path");
  if (path != auth_metadata.end() &&
      std::string_view(path->second.data(), path->second.size()).substr(0, kHealthPrefix.size()) == kHealthPrefix)
    return grpc::Status::OK;
  const auto range = auth_metadata.equal_range("authorization");
  for (auto it = range.first; it != range.second; ++it)
    if (check_.accepts(std::string_view(it->second.data(), it->second.size()))) {
      context->AddProperty("fourpop_auth", "bearer");
      return grpc::Status::OK;
    }
  return {grpc::StatusCode::UNAUTHENTICATED, "a valid bearer token is required"};
}

bool is_loopback_address(const std::string& listen) {
  std::string host = listen;
  if (host.rfind("ipv4:", 0) == 0) host = host.substr(5);
  if (host.rfind("ipv6:", 0) == 0) host = host.substr(5);
  if (!host.empty() && host.front() == '[') {
    const auto close = host.find(']');
    return close != std::string::npos && host.substr(1, close - 1) == "::1";
  }
  const auto colon = host.rfind(':');
  if (colon != std::string::npos) host = host.substr(0, colon);
  return host == "localhost" || host.rfind("127.", 0) == 0;
}

}  // namespace fourpop::server
