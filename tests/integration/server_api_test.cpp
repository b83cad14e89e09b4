// fourpopd's API in process: a real gRPC server on a loopback port over a real SQLite file, the
// real core running the jobs. Submit -> run -> query, restart, cancel, dedup, validation errors,
// bearer tokens, the health service and 16 concurrent clients.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <thread>

#include "fourpop/api/convert.hpp"
#include "fourpop/v1/service.grpc.pb.h"
#include "grpc/collision_service.hpp"
#include "job/core_runner.hpp"
#include "support/fixtures.hpp"

namespace fourpop::server {
namespace {

using namespace std::chrono_literals;
using testing::eventually;
using testing::TempDir;

// The tiny collision of the test support as the proto a client sends.
v1::CollisionSpec tiny_message(double velocity_mps = 1.0) {
  auto spec = api::to_proto(testing::tiny_spec(velocity_mps));
  spec.clear_numerics();  // let the daemon's --threads-per-job apply
  return spec;
}

// A collision that runs for many seconds: something to cancel or to interrupt.
v1::CollisionSpec long_message() {
  auto spec = tiny_message(1.0);
  spec.set_end_time_s(50.0);
  return spec;
}

// A daemon in this process: catalogue + job service + gRPC server on 127.0.0.1:<free port>.
class Daemon {
 public:
  explicit Daemon(const std::string& db, std::optional<std::string> token = std::nullopt,
                  unsigned workers = 2)
      : catalogue_(db), jobs_(catalogue_, core_collision_runner(), job_options(workers)) {
    ApiServerOptions options;
    options.listen = "127.0.0.1:0";
    options.token = std::move(token);
    server_ = std::make_unique<ApiServer>(jobs_, options);
    server_->start();
    jobs_.start();
  }
  ~Daemon() { stop(); }
  void stop() {
    if (!server_) return;
    server_->shutdown(1s);
    jobs_.stop();
    server_.reset();
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(server_->port()); }
  catalogue::Catalogue& catalogue() { return catalogue_; }

 private:
  static JobServiceOptions job_options(unsigned workers) {
    JobServiceOptions options;
    options.workers = workers;
    options.threads_per_job = 1;
    options.max_particles = 200'000;
    options.max_queued = 1000;
    options.progress_interval = 200ms;
    return options;
  }
  catalogue::Catalogue catalogue_;
  JobService jobs_;
  std::unique_ptr<ApiServer> server_;
};

class Client {
 public:
  explicit Client(const std::string& address, std::string token = {})
      : channel_(grpc::CreateChannel(address, grpc::InsecureChannelCredentials())),
        stub_(v1::CollisionService::NewStub(channel_)),
        token_(std::move(token)) {}

  std::unique_ptr<grpc::ClientContext> context(std::chrono::milliseconds timeout = 30s) const {
    auto context = std::make_unique<grpc::ClientContext>();
    context->set_deadline(std::chrono::system_clock::now() + timeout);
    if (!token_.empty()) context->AddMetadata("authorization", "Bearer " + token_);
    return context;
  }
  grpc::Status submit(const v1::CollisionSpec& spec, v1::SubmitCollisionResponse& response,
                      int priority = 0) {
    v1::SubmitCollisionRequest request;
    *request.mutable_spec() = spec;
    request.set_priority(priority);
    return stub_->SubmitCollision(context().get(), request, &response);
  }
  v1::Job get(const std::string& id) {
    v1::GetJobRequest request;
    request.set_job_id(id);
    v1::Job job;
    const auto status = stub_->GetJob(context().get(), request, &job);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return job;
  }
  bool finished(const std::string& id) {
    const auto state = get(id).state();
    return state == v1::SUCCEEDED || state == v1::FAILED || state == v1::CANCELLED;
  }
  v1::CollisionService::Stub& stub() { return *stub_; }
  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }

 private:
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::CollisionService::Stub> stub_;
  std::string token_;
};

// grpc.health.v1.Health/Check with an empty request, decoded by hand (the response is one enum
// field: 08 01 is SERVING).
grpc::Status health_check(const std::shared_ptr<grpc::Channel>& channel, bool& serving) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 5s);
  grpc::ByteBuffer request, response;
  grpc::Slice empty("");
  request = grpc::ByteBuffer(&empty, 1);
  grpc::CompletionQueue queue;
  auto call = stub.PrepareUnaryCall(&context, "/grpc.health.v1.Health/Check", request, &queue);
  call->StartCall();
  grpc::Status status;
  call->Finish(&response, &status, reinterpret_cast<void*>(1));
  void* tag = nullptr;
  bool ok = false;
  queue.Next(&tag, &ok);
  std::vector<grpc::Slice> slices;
  response.Dump(&slices);
  std::string bytes;
  for (const auto& slice : slices)
    bytes.append(reinterpret_cast<const char*>(slice.begin()), slice.size());
  serving = bytes == std::string("\x08\x01", 2);
  return status;
}

TEST(ServerApi, SubmitRunsTheRealCoreAndTheOutcomeIsQueryable) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"));
  Client client(daemon.address());
  v1::SubmitCollisionResponse submitted;
  ASSERT_TRUE(client.submit(tiny_message(1.0), submitted).ok());
  EXPECT_FALSE(submitted.duplicate());
  EXPECT_EQ(submitted.job().state(), v1::QUEUED);
  const std::string id = submitted.job().id();

  // Watch follows it to the end and the stream closes by itself.
  v1::WatchJobRequest watch_request;
  watch_request.set_job_id(id);
  auto watch_context = client.context(60s);
  auto reader = client.stub().WatchJob(watch_context.get(), watch_request);
  v1::Job update;
  v1::JobState last = v1::JOB_STATE_UNSPECIFIED;
  int updates = 0;
  while (reader->Read(&update)) {
    last = update.state();
    ++updates;
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_GE(updates, 1);
  const v1::Job job = client.get(id);
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << job.error();
  EXPECT_EQ(last, v1::SUCCEEDED);
  EXPECT_EQ(job.attempts(), 1u);
  EXPECT_DOUBLE_EQ(job.progress().fraction(), 1.0);

  v1::GetOutcomeRequest outcome_request;
  outcome_request.set_job_id(id);
  v1::Outcome outcome;
  ASSERT_TRUE(client.stub().GetOutcome(client.context().get(), outcome_request, &outcome).ok());
  EXPECT_EQ(outcome.job_id(), id);
  // Mass is conserved across the four populations plus removed particles (docs/model.md §6); the
  // tolerance is rounding of a sum of a few hundred particle masses.
  const double total = outcome.largest().mass_kg() + outcome.second().mass_kg() +
                       outcome.power_law().mass_kg() + outcome.sub_resolution().mass_kg() +
                       outcome.removed_mass_kg();
  const double initial =
      outcome.initial().target_mass_kg() + outcome.initial().projectile_mass_kg();
  EXPECT_GT(initial, 0.0);
  EXPECT_NEAR(total, initial, 1e-9 * initial);
  EXPECT_EQ(outcome.diagnostics().threads(), 1u);  // --threads-per-job applied

  v1::QueryCatalogueRequest query;
  auto* filter = query.add_filters();
  filter->set_field("velocity_mps");
  filter->set_min(0.5);
  filter->set_max(1.5);
  v1::QueryCatalogueResponse found;
  ASSERT_TRUE(client.stub().QueryCatalogue(client.context().get(), query, &found).ok());
  ASSERT_EQ(found.total(), 1u);
  EXPECT_EQ(found.entries(0).job().id(), id);
  EXPECT_DOUBLE_EQ(found.entries(0).outcome().largest().mass_kg(), outcome.largest().mass_kg());
  EXPECT_EQ(found.entries(0).outcome().fragments_size(), 0);  // include_fragments not set

  filter->set_field("no_such_column");
  const auto refused = client.stub().QueryCatalogue(client.context().get(), query, &found);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(daemon.catalogue().check_integrity().ok());
}

TEST(ServerApi, RestartKeepsEveryJobAndOutcome) {
  TempDir dir;
  const std::string db = dir.file("c.db");
  std::vector<std::string> ids;
  std::map<std::string, std::string> outcomes;
  {
    Daemon daemon(db);
    Client client(daemon.address());
    for (double v : {1.0, 1.5, 2.0}) {
      v1::SubmitCollisionResponse submitted;
      auto spec = tiny_message(v);
      spec.set_end_time_s(0.0005);  // a few steps: this test is about the catalogue
      ASSERT_TRUE(client.submit(spec, submitted).ok());
      ids.push_back(submitted.job().id());
    }
    for (const auto& id : ids) ASSERT_TRUE(eventually([&] { return client.finished(id); }, 60s));
    for (const auto& id : ids) outcomes[id] = daemon.catalogue().outcome_json(id);
  }
  Daemon daemon(db);
  Client client(daemon.address());
  v1::ListJobsRequest list;
  v1::ListJobsResponse listed;
  ASSERT_TRUE(client.stub().ListJobs(client.context().get(), list, &listed).ok());
  ASSERT_EQ(listed.jobs_size(), 3);
  for (const auto& job : listed.jobs()) {
    EXPECT_EQ(job.state(), v1::SUCCEEDED);
    EXPECT_EQ(daemon.catalogue().outcome_json(job.id()), outcomes[job.id()]);
  }
  EXPECT_TRUE(daemon.catalogue().check_integrity().ok());
}

TEST(ServerApi, CancelsQueuedAndRunningJobs) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"), std::nullopt, 1);
  Client client(daemon.address());
  v1::SubmitCollisionResponse running, queued;
  ASSERT_TRUE(client.submit(long_message(), running).ok());
  ASSERT_TRUE(client.submit(tiny_message(3.0), queued).ok());
  ASSERT_TRUE(eventually([&] { return client.get(running.job().id()).state() == v1::RUNNING; }));

  v1::CancelJobRequest cancel;
  v1::Job after;
  cancel.set_job_id(queued.job().id());
  ASSERT_TRUE(client.stub().CancelJob(client.context().get(), cancel, &after).ok());
  EXPECT_EQ(after.state(), v1::CANCELLED);

  std::this_thread::sleep_for(300ms);  // let the running job get into its time loop
  cancel.set_job_id(running.job().id());
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(client.stub().CancelJob(client.context().get(), cancel, &after).ok());
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(after.state(), v1::CANCELLED);
  EXPECT_LT(took, 1s) << "a running job took "
                      << std::chrono::duration_cast<std::chrono::milliseconds>(took).count()
                      << " ms to stop";
  cancel.set_job_id("job-000000000000");
  EXPECT_EQ(client.stub().CancelJob(client.context().get(), cancel, &after).error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_TRUE(daemon.catalogue().check_integrity().ok());
}

TEST(ServerApi, DuplicateSubmissionReturnsTheSameJob) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"));
  Client client(daemon.address());
  v1::SubmitCollisionResponse first, second;
  auto spec = tiny_message(2.5);
  spec.set_end_time_s(0.0005);
  ASSERT_TRUE(client.submit(spec, first).ok());
  ASSERT_TRUE(client.submit(spec, second).ok());
  EXPECT_FALSE(first.duplicate());
  EXPECT_TRUE(second.duplicate());
  EXPECT_EQ(first.job().id(), second.job().id());
  ASSERT_TRUE(eventually([&] { return client.finished(first.job().id()); }, 60s));
  v1::SubmitCollisionResponse third;
  ASSERT_TRUE(client.submit(spec, third).ok());
  EXPECT_TRUE(third.duplicate());  // a SUCCEEDED run is not run again
  EXPECT_EQ(third.job().id(), first.job().id());
}

TEST(ServerApi, EveryInvalidSpecFieldIsRefusedNamingTheField) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"));
  Client client(daemon.address());
  struct Case {
    const char* field;
    std::function<void(v1::CollisionSpec&)> spoil;
  };
  const std::vector<Case> cases{
      {"target.radius_m", [](auto& s) { s.mutable_target()->set_radius_m(-0.03); }},
      {"target.filling_factor", [](auto& s) { s.mutable_target()->set_filling_factor(0.7); }},
      {"projectile.radius_m", [](auto& s) { s.mutable_projectile()->set_radius_m(0.0); }},
      {"projectile.filling_factor",
       [](auto& s) { s.mutable_projectile()->set_filling_factor(0.0); }},
      {"velocity_mps", [](auto& s) { s.set_velocity_mps(-1.0); }},
      {"impact_parameter_m", [](auto& s) { s.set_impact_parameter_m(0.5); }},
      {"lattice_spacing_m",
       [](auto& s) { s.set_lattice_spacing_m(-0.001); }},  // 0 means the default
      {"end_time_s", [](auto& s) { s.set_end_time_s(0.0); }},
      {"numerics.courant_factor", [](auto& s) { s.mutable_numerics()->set_courant_factor(3.0); }},
      {"numerics.kernel", [](auto& s) { s.mutable_numerics()->set_kernel("gaussian"); }},
      {"material.preset", [](auto& s) { s.mutable_material()->set_preset("cheese"); }},
      {"snapshots.directory",
       [](auto& s) {
         s.mutable_snapshots()->set_directory("/etc");
         s.mutable_snapshots()->set_count(2);
       }},
  };
  for (const auto& c : cases) {
    auto spec = tiny_message();
    c.spoil(spec);
    v1::SubmitCollisionResponse response;
    const auto status = client.submit(spec, response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.field;
    EXPECT_NE(status.error_message().find(c.field), std::string::npos)
        << c.field << " not named in: " << status.error_message();
  }
  auto huge = tiny_message();
  huge.set_lattice_spacing_m(0.0004);  // ~2e6 particles > this daemon's 2e5
  v1::SubmitCollisionResponse response;
  EXPECT_EQ(client.submit(huge, response).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  v1::ListJobsResponse listed;
  ASSERT_TRUE(client.stub().ListJobs(client.context().get(), {}, &listed).ok());
  EXPECT_EQ(listed.jobs_size(), 0);  // nothing refused was written
}

TEST(ServerApi, BearerTokenIsRequiredExceptForTheHealthService) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"), std::string("s3cret-token"));
  v1::SubmitCollisionResponse response;
  Client anonymous(daemon.address());
  EXPECT_EQ(anonymous.submit(tiny_message(), response).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  Client wrong(daemon.address(), "s3cret-tokem");
  EXPECT_EQ(wrong.submit(tiny_message(), response).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  v1::ListJobsResponse listed;
  EXPECT_EQ(wrong.stub().ListJobs(wrong.context().get(), {}, &listed).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  Client right(daemon.address(), "s3cret-token");
  EXPECT_TRUE(right.submit(tiny_message(), response).ok());
  bool serving = false;
  EXPECT_TRUE(health_check(anonymous.channel(), serving).ok());
  EXPECT_TRUE(serving);
}

// TLS with the token checked by an AuthMetadataProcessor before any handler runs. The
// certificate is a throw-away self-signed one made with the openssl tool.
TEST(ServerApi, TlsWithBearerTokenProcessor) {
  TempDir dir;
  const std::string cert = dir.file("cert.pem"), key = dir.file("key.pem");
  const std::string command =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
      key + " -out " + cert + " >/dev/null 2>&1";
  if (std::system(command.c_str()) != 0) GTEST_SKIP() << "openssl is not available";
  catalogue::Catalogue catalogue(dir.file("c.db"));
  JobService jobs(catalogue, core_collision_runner(), {});
  ApiServerOptions options;
  options.listen = "127.0.0.1:0";
  options.token = "tls-token";
  options.tls_cert_file = cert;
  options.tls_key_file = key;
  ApiServer server(jobs, options);
  server.start();
  std::ifstream cert_file(cert);
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs.assign(std::istreambuf_iterator<char>(cert_file), {});
  grpc::ChannelArguments arguments;
  arguments.SetSslTargetNameOverride("localhost");
  auto channel = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(server.port()),
                                           grpc::SslCredentials(ssl), arguments);
  auto stub = v1::CollisionService::NewStub(channel);
  v1::ListJobsResponse listed;
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + 10s);
    EXPECT_EQ(stub->ListJobs(&context, {}, &listed).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
  }
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + 10s);
    context.AddMetadata("authorization", "Bearer tls-token");
    const auto status = stub->ListJobs(&context, {}, &listed);
    EXPECT_TRUE(status.ok()) << status.error_message();
  }
  bool serving = false;
  const auto health = health_check(channel, serving);
  EXPECT_TRUE(health.ok()) << health.error_message();
  EXPECT_TRUE(serving);
  server.shutdown(1s);
}

TEST(ServerApi, RefusesToListenOffLoopbackWithoutAToken) {
  TempDir dir;
  catalogue::Catalogue catalogue(dir.file("c.db"));
  JobService jobs(catalogue, core_collision_runner(), {});
  ApiServerOptions options;
  options.listen = "0.0.0.0:0";
  ApiServer server(jobs, options);
  EXPECT_THROW(server.start(), std::runtime_error);
  EXPECT_TRUE(is_loopback_address("127.0.0.1:50051"));
  EXPECT_TRUE(is_loopback_address("[::1]:50051"));
  // A host name is off loopback for this rule (tests/unit/server_listen_address_test.cpp).
  EXPECT_FALSE(is_loopback_address("localhost:1"));
  EXPECT_FALSE(is_loopback_address("[::]:50051"));
  EXPECT_FALSE(is_loopback_address("10.0.0.1:50051"));
}

TEST(ServerApi, SixteenConcurrentClientsSubmitAndQueryWithoutErrors) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"));
  std::atomic<int> failures{0};
  std::mutex messages_mutex;
  std::vector<std::string> messages;
  std::vector<std::thread> clients;
  for (int c = 0; c < 16; ++c)
    clients.emplace_back([&, c] {
      Client client(daemon.address());
      for (int i = 0; i < 4; ++i) {
        v1::SubmitCollisionResponse response;
        // short end times keep the workers' share of this test small; velocities are all distinct
        auto spec = tiny_message(0.5 + 0.01 * (c * 4 + i));
        spec.set_end_time_s(0.0002);
        auto status = client.submit(spec, response);
        v1::QueryCatalogueRequest query;
        query.add_states(v1::QUEUED);
        query.add_states(v1::RUNNING);
        query.add_states(v1::SUCCEEDED);
        v1::QueryCatalogueResponse found;
        if (status.ok())
          status = client.stub().QueryCatalogue(client.context().get(), query, &found);
        v1::ListJobsResponse listed;
        if (status.ok()) status = client.stub().ListJobs(client.context().get(), {}, &listed);
        if (!status.ok()) {
          ++failures;
          std::lock_guard lock(messages_mutex);
          messages.push_back(status.error_message());
        }
      }
    });
  for (auto& thread : clients) thread.join();
  EXPECT_EQ(failures.load(), 0) << (messages.empty() ? "" : messages.front());
  v1::ListJobsRequest list;
  list.set_page_size(1000);
  v1::ListJobsResponse listed;
  Client client(daemon.address());
  ASSERT_TRUE(client.stub().ListJobs(client.context().get(), list, &listed).ok());
  EXPECT_EQ(listed.jobs_size(), 64);
  EXPECT_TRUE(daemon.catalogue().check_integrity().ok());
}

}  // namespace
}  // namespace fourpop::server
