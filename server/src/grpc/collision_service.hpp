#pragma once
// The gRPC adapter of fourpopd: fourpop.v1.CollisionService on the synchronous API. Each handler
// maps proto -> domain, calls the JobService, and maps domain errors -> status codes:
// SpecError / InvalidArgument -> INVALID_ARGUMENT, NotFound -> NOT_FOUND, ResourceExhausted ->
// RESOURCE_EXHAUSTED, FailedPrecondition -> FAILED_PRECONDITION, a busy database -> UNAVAILABLE.
// Simulations run on the worker pool only, never on a gRPC thread.
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "fourpop/v1/service.grpc.pb.h"
#include "grpc/auth.hpp"
#include "grpc/listen_address.hpp"
#include "grpc/watch_slots.hpp"
#include "job/job_service.hpp"

namespace fourpop::server {

class ReflectionService;  // grpc/reflection_service.hpp

v1::Job to_proto(const Job& job);

// Error messages sent to clients are at most this long; longer ones are cut with
// their full size named.
inline constexpr std::size_t kMaxErrorMessageBytes = 1024;
std::string bounded_error_message(std::string message);

class CollisionServiceImpl final : public v1::CollisionService::Service {
 public:
  CollisionServiceImpl(JobService& jobs, const TokenCheck& auth, WatchLimits watch_limits = {})
      : jobs_(jobs), auth_(auth), watch_slots_(watch_limits) {}
  // Ends open Watch streams (UNAVAILABLE) so a shutdown need not wait for its deadline.
  void close() { closing_ = true; }

  grpc::Status SubmitCollision(grpc::ServerContext* context,
                               const v1::SubmitCollisionRequest* request,
                               v1::SubmitCollisionResponse* response) override;
  grpc::Status SubmitSweep(grpc::ServerContext* context, const v1::SubmitSweepRequest* request,
                           v1::SubmitSweepResponse* response) override;
  grpc::Status GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request,
                      v1::Job* response) override;
  grpc::Status WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                        grpc::ServerWriter<v1::Job>* writer) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status QueryCatalogue(grpc::ServerContext* context,
                              const v1::QueryCatalogueRequest* request,
                              v1::QueryCatalogueResponse* response) override;
  grpc::Status PredictOutcome(grpc::ServerContext* context,
                              const v1::PredictOutcomeRequest* request,
                              v1::PredictOutcomeResponse* response) override;
  grpc::Status GetOutcome(grpc::ServerContext* context, const v1::GetOutcomeRequest* request,
                          v1::Outcome* response) override;

 private:
  JobService& jobs_;
  const TokenCheck& auth_;
  WatchSlots watch_slots_;
  WatchJobReads watch_reads_;
  std::atomic<bool> closing_{false};
};

struct ApiServerOptions {
  std::string listen = "127.0.0.1:50051";
  std::optional<std::string> token;  // bearer token; required unless listen is literal loopback
  std::string tls_cert_file;         // PEM; with tls_key_file, serve TLS
  std::string tls_key_file;
  std::size_t max_receive_bytes = 4 * 1024 * 1024;
  WatchLimits watch_limits;  // open WatchJob streams, per daemon and per client address
};

// The daemon's gRPC server: CollisionService, grpc.health.v1 and reflection on one port; with a
// token configured, everything but health needs it.
class ApiServer {
 public:
  ApiServer(JobService& jobs, ApiServerOptions options);
  ~ApiServer();
  // Throws std::runtime_error for a refused configuration (an address parse_listen_address
  // refuses, off literal loopback without a token, half a TLS pair, unreadable files),
  // InvalidTokenError for a token gRPC metadata cannot carry, or when the address cannot be bound.
  void start();
  int port() const { return port_; }  // the bound port (useful with "127.0.0.1:0")
  // Stops accepting calls; calls still open at the deadline (Watch streams) are cancelled.
  void shutdown(std::chrono::milliseconds deadline);

 private:
  JobService& jobs_;
  ApiServerOptions options_;
  TokenCheck auth_;
  std::unique_ptr<CollisionServiceImpl> service_;
  std::unique_ptr<ReflectionService> reflection_;
  std::shared_ptr<BearerTokenProcessor> processor_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
};

}  // namespace fourpop::server
