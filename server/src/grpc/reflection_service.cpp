#include "grpc/reflection_service.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

namespace fourpop::server {
namespace {

namespace pb = google::protobuf;
constexpr const char* kMethod = "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo";

void set_error(reflection::ServerReflectionResponse& response, grpc::StatusCode code,
               const std::string& message) {
  auto* error = response.mutable_error_response();
  error->set_error_code(static_cast<int>(code));
  error->set_error_message(message);
}

// The file and, transitively, every file it imports, each once per stream.
void add_file(const pb::FileDescriptor& file, std::set<std::string>& sent,
              reflection::FileDescriptorResponse& out) {
  if (!sent.insert(file.name()).second) return;
  pb::FileDescriptorProto proto;
  file.CopyTo(&proto);
  out.add_file_descriptor_proto(proto.SerializeAsString());
  for (int i = 0; i < file.dependency_count(); ++i) add_file(*file.dependency(i), sent, out);
}

}  // namespace

reflection::ServerReflectionResponse ReflectionService::answer(
    const reflection::ServerReflectionRequest& request, std::set<std::string>& sent) const {
  const pb::DescriptorPool& pool = *pb::DescriptorPool::generated_pool();
  reflection::ServerReflectionResponse response;
  response.set_valid_host(request.host());
  *response.mutable_original_request() = request;
  const auto files = [&](const pb::FileDescriptor* file, const std::string& what) {
    if (!file) return set_error(response, grpc::StatusCode::NOT_FOUND, what + " not found");
    // A repeated request for a file already sent still answers with that file.
    sent.erase(file->name());
    add_file(*file, sent, *response.mutable_file_descriptor_response());
  };
  using Request = reflection::ServerReflectionRequest;
  switch (request.message_request_case()) {
    case Request::kListServices:
      for (const auto& name : services_)
        response.mutable_list_services_response()->add_service()->set_name(name);
      break;
    case Request::kFileByFilename:
      files(pool.FindFileByName(request.file_by_filename()), "file");
      break;
    case Request::kFileContainingSymbol:
      files(pool.FindFileContainingSymbol(request.file_containing_symbol()), "symbol");
      break;
    case Request::kFileContainingExtension: {
      const auto& wanted = request.file_containing_extension();
      const pb::Descriptor* type = pool.FindMessageTypeByName(wanted.containing_type());
      const pb::FieldDescriptor* extension =
          type ? pool.FindExtensionByNumber(type, wanted.extension_number()) : nullptr;
      files(extension ? extension->file() : nullptr, "extension");
      break;
    }
    case Request::kAllExtensionNumbersOfType: {
      const pb::Descriptor* type =
          pool.FindMessageTypeByName(request.all_extension_numbers_of_type());
      if (!type) {
        set_error(response, grpc::StatusCode::NOT_FOUND, "type not found");
        break;
      }
      std::vector<const pb::FieldDescriptor*> extensions;
      pool.FindAllExtensions(type, &extensions);
      auto* numbers = response.mutable_all_extension_numbers_response();
      numbers->set_base_type_name(type->full_name());
      for (const auto* extension : extensions) numbers->add_extension_number(extension->number());
      break;
    }
    default:
      set_error(response, grpc::StatusCode::UNIMPLEMENTED, "unknown reflection request");
  }
  return response;
}

grpc::Status ReflectionService::ServerReflectionInfo(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<reflection::ServerReflectionResponse,
                             reflection::ServerReflectionRequest>* stream) {
  if (auto status = auth_.check_call(*context, kMethod); !status.ok()) return status;
  std::set<std::string> sent;
  reflection::ServerReflectionRequest request;
  while (stream->Read(&request)) {
    if (!stream->Write(answer(request, sent))) break;
  }
  return grpc::Status::OK;
}

}  // namespace fourpop::server
