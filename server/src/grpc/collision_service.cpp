#include "grpc/collision_service.hpp"

#include <google/protobuf/reflection.h>
#include <google/protobuf/util/json_util.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "fourpop/api/bearer_token.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/api/predict.hpp"
#include "fourpop/error.hpp"
#include "grpc/reflection_service.hpp"

namespace fourpop::server {
namespace {

constexpr const char* kServiceName = "fourpop.v1.CollisionService";
// Responses stay below the clients' default 4 MiB receive limit with room for framing.
constexpr std::size_t kMaxResponseBytes = 3 * 1024 * 1024 + 512 * 1024;

}  // namespace

std::string bounded_error_message(std::string message) {
  // The message travels in the grpc-message trailer; clients refuse metadata above 8 KiB
  // ("received initial metadata size exceeds limit"), which would hide the field name.
  if (message.size() <= kMaxErrorMessageBytes) return message;
  std::size_t cut = kMaxErrorMessageBytes - 64;
  while (cut > 0 && (static_cast<unsigned char>(message[cut]) & 0xC0) == 0x80) --cut;
  const std::size_t full = message.size();
  message.resize(cut);
  return message + "… (message cut, " + std::to_string(full) + " bytes)";
}

namespace {

grpc::Status status(grpc::StatusCode code, const char* what) {
  return {code, bounded_error_message(what)};
}

// Runs a handler body and maps the domain's exceptions onto status codes (docs/design.md §7).
template <typename Body>
grpc::Status guarded(const char* method, Body&& body) {
  try {
    return body();
  } catch (const SpecError& error) {
    return status(grpc::StatusCode::INVALID_ARGUMENT, error.what());
  } catch (const InvalidArgument& error) {
    return status(grpc::StatusCode::INVALID_ARGUMENT, error.what());
  } catch (const NotFound& error) {
    return status(grpc::StatusCode::NOT_FOUND, error.what());
  } catch (const ResourceExhausted& error) {
    return status(grpc::StatusCode::RESOURCE_EXHAUSTED, error.what());
  } catch (const FailedPrecondition& error) {
    return status(grpc::StatusCode::FAILED_PRECONDITION, error.what());
  } catch (const StorageError& error) {
    spdlog::error("{}: catalogue error: {}", method, error.what());
    if (error.busy()) return {grpc::StatusCode::UNAVAILABLE, "the catalogue is busy, retry"};
    return {grpc::StatusCode::INTERNAL,
            bounded_error_message(std::string("catalogue error: ") + error.what())};
  } catch (const std::exception& error) {
    spdlog::error("{}: {}", method, bounded_error_message(error.what()));
    return status(grpc::StatusCode::INTERNAL, error.what());
  }
}

v1::JobState to_proto(JobState state) {
  switch (state) {
    case JobState::queued:
      return v1::QUEUED;
    case JobState::running:
      return v1::RUNNING;
    case JobState::succeeded:
      return v1::SUCCEEDED;
    case JobState::failed:
      return v1::FAILED;
    case JobState::cancelled:
      return v1::CANCELLED;
  }
  return v1::JOB_STATE_UNSPECIFIED;
}

std::vector<JobState> states_from_proto(const google::protobuf::RepeatedField<int>& states,
                                        const char* field) {
  std::vector<JobState> out;
  for (int i = 0; i < states.size(); ++i) {
    const auto state = job_state_from_name(v1::JobState_Name(static_cast<v1::JobState>(states[i])));
    if (!state)
      throw InvalidArgument(std::string(field) + "[" + std::to_string(i) + "]",
                            "must be one of QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED");
    out.push_back(*state);
  }
  return out;
}

SubmittedSpec submitted_spec(const v1::CollisionSpec& message) {
  return {api::from_proto(message), message.has_numerics() && message.numerics().has_threads()};
}

v1::Outcome outcome_from_json(const std::string& json) {
  v1::Outcome outcome;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;  // an outcome written by a newer daemon still reads
  const auto status = google::protobuf::util::JsonStringToMessage(json, &outcome, options);
  if (!status.ok())
    throw std::runtime_error("stored outcome unreadable: " + std::string(status.message()));
  return outcome;
}

std::string read_file(const std::string& path, const char* what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(std::string("cannot read the ") + what + " " + path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

v1::Job to_proto(const Job& job) {
  v1::Job out;
  out.set_id(job.id);
  out.set_state(to_proto(job.state));
  *out.mutable_spec() = api::to_proto(job.spec);
  out.set_priority(job.priority);
  out.set_sweep_id(job.sweep_id);
  out.set_created_at(job.created_at);
  out.set_started_at(job.started_at);
  out.set_finished_at(job.finished_at);
  out.set_error(job.error);
  out.set_attempts(job.attempts);
  // Before its first report a job shows the end time resolved at submission.
  SimulationProgress progress = job.progress;
  if (!(progress.end_time_s > 0)) progress.end_time_s = job.end_time_s;
  *out.mutable_progress() = api::to_proto(progress);
  if (job.state == JobState::succeeded) {
    out.mutable_progress()->set_fraction(1.0);
    out.mutable_progress()->clear_settling();
  }
  return out;
}

grpc::Status CollisionServiceImpl::SubmitCollision(grpc::ServerContext* context,
                                                   const v1::SubmitCollisionRequest* request,
                                                   v1::SubmitCollisionResponse* response) {
  if (auto status = auth_.check(*context, "SubmitCollision"); !status.ok()) return status;
  return guarded("SubmitCollision", [&] {
    if (!request->has_spec()) throw SpecError("spec", "a collision spec is required");
    const auto submitted = jobs_.submit(submitted_spec(request->spec()), request->priority());
    *response->mutable_job() = to_proto(submitted.job);
    response->set_duplicate(submitted.duplicate);
    return grpc::Status::OK;
  });
}

grpc::Status CollisionServiceImpl::SubmitSweep(grpc::ServerContext* context,
                                               const v1::SubmitSweepRequest* request,
                                               v1::SubmitSweepResponse* response) {
  if (auto status = auth_.check(*context, "SubmitSweep"); !status.ok()) return status;
  return guarded("SubmitSweep", [&] {
    if (!request->has_base()) throw SpecError("base", "a base collision spec is required");
    const auto& grid = request->grid();
    SweepAxes axes;
    // Each axis's list from the grid field of its name (tests/unit/server_job_service_test.cpp
    // checks that the grid's fields and kSweepAxes are the same set).
    const auto* reflection = grid.GetReflection();
    for (const SweepAxis& axis : kSweepAxes) {
      const auto* field = grid.GetDescriptor()->FindFieldByName(axis.grid_field);
      if (field == nullptr) throw std::logic_error(std::string("no SweepGrid.") + axis.grid_field);
      const auto values = reflection->GetRepeatedFieldRef<double>(grid, field);
      (axes.*axis.values).assign(values.begin(), values.end());
    }
    const auto result = jobs_.submit_sweep(submitted_spec(request->base()), axes,
                                           request->priority(), api::to_json(grid, false));
    response->set_sweep_id(result.sweep_id);
    for (const auto& submitted : result.jobs) *response->add_jobs() = to_proto(submitted.job);
    return grpc::Status::OK;
  });
}

grpc::Status CollisionServiceImpl::GetJob(grpc::ServerContext* context,
                                          const v1::GetJobRequest* request, v1::Job* response) {
  if (auto status = auth_.check(*context, "GetJob"); !status.ok()) return status;
  return guarded("GetJob", [&] {
    *response = to_proto(jobs_.get(request->job_id()));
    return grpc::Status::OK;
  });
}

grpc::Status CollisionServiceImpl::WatchJob(grpc::ServerContext* context,
                                            const v1::WatchJobRequest* request,
                                            grpc::ServerWriter<v1::Job>* writer) {
  if (auto status = auth_.check(*context, "WatchJob"); !status.ok()) return status;
  // Each open watch holds this thread until the job ends: capped (grpc/watch_slots.hpp).
  std::string refusal;
  const auto slot = watch_slots_.acquire(context->peer(), refusal);
  if (!slot) {
    spdlog::warn("WatchJob refused for {}: {}", printable_for_log(context->peer()), refusal);
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, refusal};
  }
  return guarded("WatchJob", [&]() -> grpc::Status {
    std::string last_sent;
    std::uint64_t seen = jobs_.change_count();
    auto last_write = std::chrono::steady_clock::now() - std::chrono::seconds(1);
    for (;;) {
      const Job job =
          watch_reads_.get(request->job_id(), seen, [&] { return jobs_.get(request->job_id()); });
      const v1::Job message = to_proto(job);
      std::string serialized = message.SerializeAsString();
      if (serialized != last_sent) {
        // At most a few updates a second; a transition into a final state always goes out.
        const auto now = std::chrono::steady_clock::now();
        if (is_finished(job.state) || now - last_write >= std::chrono::milliseconds(250)) {
          if (!writer->Write(message)) return grpc::Status::CANCELLED;
          last_sent = std::move(serialized);
          last_write = now;
        }
      }
      if (is_finished(job.state)) return grpc::Status::OK;
      if (context->IsCancelled()) return grpc::Status::CANCELLED;
      if (closing_ || jobs_.stopping())
        return {grpc::StatusCode::UNAVAILABLE, "the daemon is stopping"};
      seen = jobs_.wait_for_change(seen, std::chrono::milliseconds(250));
    }
  });
}

grpc::Status CollisionServiceImpl::CancelJob(grpc::ServerContext* context,
                                             const v1::CancelJobRequest* request,
                                             v1::Job* response) {
  if (auto status = auth_.check(*context, "CancelJob"); !status.ok()) return status;
  return guarded("CancelJob", [&] {
    *response = to_proto(jobs_.cancel(request->job_id()));
    return grpc::Status::OK;
  });
}

grpc::Status CollisionServiceImpl::ListJobs(grpc::ServerContext* context,
                                            const v1::ListJobsRequest* request,
                                            v1::ListJobsResponse* response) {
  if (auto status = auth_.check(*context, "ListJobs"); !status.ok()) return status;
  return guarded("ListJobs", [&] {
    catalogue::ListJobsQuery query;
    query.states = states_from_proto(request->states(), "states");
    query.sweep_id = request->sweep_id();
    query.page_size = request->page_size();
    query.page_token = request->page_token();
    const auto result = jobs_.catalogue().list_jobs(query);
    for (const auto& job : result.jobs) *response->add_jobs() = to_proto(job);
    response->set_next_page_token(result.next_page_token);
    return grpc::Status::OK;
  });
}

grpc::Status CollisionServiceImpl::QueryCatalogue(grpc::ServerContext* context,
                                                  const v1::QueryCatalogueRequest* request,
                                                  v1::QueryCatalogueResponse* response) {
  if (auto status = auth_.check(*context, "QueryCatalogue"); !status.ok()) return status;
  return guarded("QueryCatalogue", [&] {
    catalogue::CatalogueQuery query;
    for (int i = 0; i < request->filters_size(); ++i) {
      const auto& filter = request->filters(i);
      catalogue::RangeCondition range{filter.field(), std::nullopt, std::nullopt};
      if (filter.has_min()) range.min = filter.min();
      if (filter.has_max()) range.max = filter.max();
      query.ranges.push_back(std::move(range));
    }
    for (int i = 0; i < request->broad_size(); ++i) {
      const auto value = static_cast<v1::BroadClass>(request->broad(i));
      if (value == v1::BROAD_CLASS_UNSPECIFIED || !v1::BroadClass_IsValid(value))
        throw InvalidArgument("broad[" + std::to_string(i) + "]",
                              "must be STICKING, BOUNCING or FRAGMENTATION");
      query.broad.push_back(v1::BroadClass_Name(value));
    }
    for (int i = 0; i < request->guttler_size(); ++i) {
      const auto value = static_cast<v1::GuttlerType>(request->guttler(i));
      if (value == v1::GUTTLER_TYPE_UNSPECIFIED || !v1::GuttlerType_IsValid(value))
        throw InvalidArgument("guttler[" + std::to_string(i) + "]",
                              "must be a Güttler type S1_S3 ... F3 or a transition");
      query.guttler.push_back(v1::GuttlerType_Name(value));
    }
    query.states = states_from_proto(request->states(), "states");
    query.order_by = request->order_by();
    query.descending = request->descending();
    query.page_size = request->page_size();
    query.page_token = request->page_token();
    // A page of large outcomes (fragments included) may not fit one response: shrink the page
    // until it does; the next-page token carries the offset, so paging stays exact.
    for (;;) {
      response->Clear();
      const auto result = jobs_.catalogue().query(query);
      for (const auto& entry : result.entries) {
        auto* out = response->add_entries();
        *out->mutable_job() = to_proto(entry.job);
        if (!entry.outcome_json.empty()) {
          *out->mutable_outcome() = outcome_from_json(entry.outcome_json);
          if (!request->include_fragments()) out->mutable_outcome()->clear_fragments();
        }
      }
      response->set_next_page_token(result.next_page_token);
      response->set_total(result.total);
      if (response->ByteSizeLong() <= kMaxResponseBytes || result.entries.size() <= 1) break;
      query.page_size = static_cast<std::uint32_t>(result.entries.size() / 2);
    }
    return grpc::Status::OK;
  });
}

grpc::Status CollisionServiceImpl::GetOutcome(grpc::ServerContext* context,
                                              const v1::GetOutcomeRequest* request,
                                              v1::Outcome* response) {
  if (auto status = auth_.check(*context, "GetOutcome"); !status.ok()) return status;
  return guarded("GetOutcome", [&] {
    const Job job = jobs_.get(request->job_id());
    if (job.state != JobState::succeeded)
      throw FailedPrecondition("job " + job.id + " is " + job_state_name(job.state) +
                               (job.state == JobState::failed ? ": " + job.error : std::string()) +
                               "; only a SUCCEEDED job has an outcome");
    *response = outcome_from_json(jobs_.catalogue().outcome_json(job.id));
    return grpc::Status::OK;
  });
}

grpc::Status CollisionServiceImpl::PredictOutcome(grpc::ServerContext* context,
                                                  const v1::PredictOutcomeRequest* request,
                                                  v1::PredictOutcomeResponse* response) {
  if (auto status = auth_.check(*context, "PredictOutcome"); !status.ok()) return status;
  return guarded("PredictOutcome", [&] {
    if (!request->has_spec()) throw SpecError("spec", "a collision spec is required");
    const CollisionSpec spec = api::from_proto(request->spec());
    validate_spec(spec, kMaxParticlesPerRun);
    // The candidates: succeeded jobs whose spec columns equal this spec's (api::predict_outcome
    // compares the rest, the material and numerics included, and skips the unsettled).
    catalogue::CatalogueQuery query;
    const std::pair<const char*, double> equal[] = {
        {"target_radius_m", spec.target.radius_m},
        {"projectile_radius_m", spec.projectile.radius_m},
        {"target_filling_factor", spec.target.filling_factor},
        {"projectile_filling_factor", spec.projectile.filling_factor},
        {"impact_parameter_m", spec.impact_parameter_m},
        {"lattice_spacing_m", spec.lattice_spacing_m}};
    for (const auto& [field, value] : equal) query.ranges.push_back({field, value, value});
    query.page_size = 1000;
    std::vector<v1::Outcome> candidates;
    do {
      const auto result = jobs_.catalogue().query(query);
      for (const auto& entry : result.entries)
        if (!entry.outcome_json.empty()) {
          candidates.push_back(outcome_from_json(entry.outcome_json));
          candidates.back().clear_fragments();
        }
      query.page_token = result.next_page_token;
    } while (!query.page_token.empty());
    *response = api::predict_outcome(spec, candidates,
                                     request->has_max_log_velocity_distance()
                                         ? request->max_log_velocity_distance()
                                         : api::kDefaultMaxLogVelocityDistance);
    return grpc::Status::OK;
  });
}

ApiServer::ApiServer(JobService& jobs, ApiServerOptions options)
    : jobs_(jobs), options_(std::move(options)), auth_(options_.token) {}

ApiServer::~ApiServer() {
  shutdown(std::chrono::milliseconds(0));
}

void ApiServer::start() {
  const bool tls = !options_.tls_cert_file.empty() || !options_.tls_key_file.empty();
  if (tls && (options_.tls_cert_file.empty() || options_.tls_key_file.empty()))
    throw std::runtime_error("TLS needs both --tls-cert and --tls-key");
  ListenAddress address;
  try {
    address = parse_listen_address(options_.listen);
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(std::string("--listen: ") + error.what());
  }
  if (options_.token)
    if (const auto problem = api::bearer_token_problem(*options_.token))
      throw InvalidTokenError("the bearer token: " + *problem);
  if (!address.loopback() && !options_.token)
    throw std::runtime_error(token_required_refusal(options_.listen, address));
  if (!tls && !address.loopback())
    spdlog::warn(
        "serving {} without TLS: the bearer token crosses the network in clear text "
        "(use --tls-cert and --tls-key)",
        options_.listen);
  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (tls) {
    grpc::SslServerCredentialsOptions ssl;
    ssl.pem_key_cert_pairs.push_back({read_file(options_.tls_key_file, "TLS key"),
                                      read_file(options_.tls_cert_file, "TLS certificate")});
    credentials = grpc::SslServerCredentials(ssl);
    if (auth_.enabled()) {
      processor_ = std::make_shared<BearerTokenProcessor>(auth_);
      credentials->SetAuthMetadataProcessor(processor_);
    }
  } else {
    // Never a metadata processor here: on insecure credentials it aborts the process. The
    // handlers check the token themselves.
    credentials = grpc::InsecureServerCredentials();
  }

  grpc::EnableDefaultHealthCheckService(true);
  service_ = std::make_unique<CollisionServiceImpl>(jobs_, auth_, options_.watch_limits);
  // Our own reflection, not gRPC's plugin: that one answers without the token on plain TCP.
  reflection_ = std::make_unique<ReflectionService>(
      auth_, std::vector<std::string>{kServiceName, "grpc.health.v1.Health",
                                      reflection::ServerReflection::service_full_name()});
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options_.listen, credentials, &port_);
  builder.RegisterService(service_.get());
  builder.RegisterService(reflection_.get());
  builder.SetMaxReceiveMessageSize(static_cast<int>(options_.max_receive_bytes));
  server_ = builder.BuildAndStart();
  if (!server_ || port_ == 0) {
    server_.reset();
    throw std::runtime_error("cannot listen on " + options_.listen);
  }
  auto* health = server_->GetHealthCheckService();
  health->SetServingStatus(true);
  health->SetServingStatus(kServiceName, true);
  spdlog::info("listening on {} (port {}, {}{})", options_.listen, port_, tls ? "TLS" : "plaintext",
               auth_.enabled() ? ", bearer token required" : "");
}

void ApiServer::shutdown(std::chrono::milliseconds deadline) {
  if (!server_) return;
  server_->GetHealthCheckService()->SetServingStatus(false);
  service_->close();
  // With a deadline: open Watch streams would otherwise hold Shutdown forever.
  server_->Shutdown(std::chrono::system_clock::now() + deadline);
  server_->Wait();
  server_.reset();
}

}  // namespace fourpop::server
