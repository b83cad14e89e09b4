#pragma once
// grpc.reflection.v1alpha served by fourpopd itself, from the generated descriptor pool, so that
// it goes through the same TokenCheck as every CollisionService call: with a token configured,
// reflection needs it on plain TCP as over TLS (gRPC's own reflection plugin answered anyone on
// plain TCP, where no metadata processor can run; docs/toolchain.md). Health stays open.
#include <set>
#include <string>
#include <vector>

#include "grpc/auth.hpp"
#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"

namespace fourpop::server {

namespace reflection = grpc::reflection::v1alpha;

class ReflectionService final : public reflection::ServerReflection::Service {
 public:
  // `services`: the full names list_services answers with.
  ReflectionService(const TokenCheck& auth, std::vector<std::string> services)
      : auth_(auth), services_(std::move(services)) {}

  grpc::Status ServerReflectionInfo(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<reflection::ServerReflectionResponse,
                               reflection::ServerReflectionRequest>* stream) override;

  // The answer to one request; `sent` holds the files this stream has already been given (each
  // file descriptor goes out once per stream, its dependencies before nothing else needs them).
  reflection::ServerReflectionResponse answer(const reflection::ServerReflectionRequest& request,
                                              std::set<std::string>& sent) const;

 private:
  const TokenCheck& auth_;
  std::vector<std::string> services_;
};

}  // namespace fourpop::server
