#pragma once
// The standard gRPC health check (grpc.health.v1.Health/Check) without generated code: its
// request and response are one-field messages, encoded here by hand.
#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <optional>
#include <string>

namespace fourpop::client {

enum class ServingStatus { unknown = 0, serving = 1, not_serving = 2, service_unknown = 3 };

const char* serving_status_name(ServingStatus status);

// HealthCheckRequest{service = 1 (string)} in protobuf wire format.
std::string encode_health_request(const std::string& service);
// HealthCheckResponse{status = 1 (enum)}; nullopt for bytes that are not such a message.
std::optional<ServingStatus> decode_health_response(const std::string& bytes);

// One Check call with the given (deadline-carrying) context.
grpc::Status check_health(const std::shared_ptr<grpc::Channel>& channel,
                          grpc::ClientContext& context, const std::string& service,
                          ServingStatus& status);

}  // namespace fourpop::client
