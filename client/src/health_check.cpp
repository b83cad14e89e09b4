#include "health_check.hpp"

#include <grpcpp/generic/generic_stub.h>

namespace fourpop::client {
namespace {

void append_varint(std::string& out, std::uint64_t value) {
  while (value >= 0x80) {
    out += static_cast<char>((value & 0x7F) | 0x80);
    value >>= 7;
  }
  out += static_cast<char>(value);
}

bool read_varint(const std::string& in, std::size_t& at, std::uint64_t& value) {
  value = 0;
  for (int shift = 0; shift < 64 && at < in.size(); shift += 7) {
    const auto byte = static_cast<unsigned char>(in[at++]);
    value |= std::uint64_t(byte & 0x7F) << shift;
    if (!(byte & 0x80)) return true;
  }
  return false;
}

}  // namespace

const char* serving_status_name(ServingStatus status) {
  switch (status) {
    case ServingStatus::unknown:
      return "UNKNOWN";
    case ServingStatus::serving:
      return "SERVING";
    case ServingStatus::not_serving:
      return "NOT_SERVING";
    case ServingStatus::service_unknown:
      return "SERVICE_UNKNOWN";
  }
  return "UNKNOWN";
}

std::string encode_health_request(const std::string& service) {
  std::string bytes;
  if (service.empty()) return bytes;  // proto3 leaves an empty string out
  bytes += static_cast<char>(0x0A);   // field 1, length-delimited
  append_varint(bytes, service.size());
  return bytes + service;
}

std::optional<ServingStatus> decode_health_response(const std::string& bytes) {
  ServingStatus status = ServingStatus::unknown;  // absent field = proto3 default
  std::size_t at = 0;
  while (at < bytes.size()) {
    std::uint64_t key = 0;
    if (!read_varint(bytes, at, key)) return std::nullopt;
    const auto field = key >> 3;
    const auto wire_type = key & 7;
    std::uint64_t value = 0;
    if (wire_type == 0) {
      if (!read_varint(bytes, at, value)) return std::nullopt;
      if (field == 1) {
        if (value > 3) return std::nullopt;
        status = static_cast<ServingStatus>(value);
      }
    } else if (wire_type == 2) {  // skip an unknown length-delimited field
      if (!read_varint(bytes, at, value) || value > bytes.size() - at) return std::nullopt;
      at += value;
    } else {
      return std::nullopt;
    }
  }
  return status;
}

grpc::Status check_health(const std::shared_ptr<grpc::Channel>& channel,
                          grpc::ClientContext& context, const std::string& service,
                          ServingStatus& status) {
  grpc::GenericStub stub(channel);
  const std::string request_bytes = encode_health_request(service);
  grpc::Slice slice(request_bytes);
  grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer response;
  grpc::CompletionQueue queue;
  auto call = stub.PrepareUnaryCall(&context, "/grpc.health.v1.Health/Check", request, &queue);
  call->StartCall();
  grpc::Status result;
  call->Finish(&response, &result, reinterpret_cast<void*>(1));
  void* tag = nullptr;
  bool ok = false;
  queue.Next(&tag, &ok);
  queue.Shutdown();
  while (queue.Next(&tag, &ok)) {
  }
  if (!result.ok()) return result;
  std::vector<grpc::Slice> slices;
  if (!response.Dump(&slices).ok())
    return grpc::Status(grpc::StatusCode::INTERNAL, "unreadable health response");
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  const auto decoded = decode_health_response(bytes);
  if (!decoded) return grpc::Status(grpc::StatusCode::INTERNAL, "malformed health response");
  status = *decoded;
  return result;
}

}  // namespace fourpop::client
