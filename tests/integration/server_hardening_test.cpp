// Input edges and the audit trail against a real gRPC server in this process: refused
// authentication leaves an audit line (peer, method, reason, never the token), rate-limited; a 20
// KB name comes back as a short INVALID_ARGUMENT naming the field; a message above the 4 MiB
// receive limit is refused naming the limit; a NaN filter bound is refused and ±inf is an open end;
// reflection needs the token like the API; filters and open watches are capped.
#include <google/protobuf/descriptor.pb.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "fourpop/api/convert.hpp"
#include "fourpop/v1/service.grpc.pb.h"
#include "grpc/auth.hpp"
#include "grpc/collision_service.hpp"
#include "grpc/reflection_service.hpp"
#include "job/core_runner.hpp"
#include "support/fixtures.hpp"

namespace fourpop::server {
namespace {

using namespace std::chrono_literals;
using testing::TempDir;

class Daemon {
 public:
  Daemon(const std::string& db, std::optional<std::string> token)
      : catalogue_(db), jobs_(catalogue_, core_collision_runner(), job_options()) {
    ApiServerOptions options;
    options.listen = "127.0.0.1:0";
    options.token = std::move(token);
    server_ = std::make_unique<ApiServer>(jobs_, options);
    server_->start();
  }
  ~Daemon() { server_->shutdown(1s); }
  std::string address() const { return "127.0.0.1:" + std::to_string(server_->port()); }

 private:
  static JobServiceOptions job_options() {
    JobServiceOptions options;
    options.workers = 1;
    options.max_particles = 200'000;
    return options;  // the workers never start: nothing here needs a job to run
  }
  catalogue::Catalogue catalogue_;
  JobService jobs_;
  std::unique_ptr<ApiServer> server_;
};

std::unique_ptr<v1::CollisionService::Stub> stub(const std::string& address) {
  grpc::ChannelArguments arguments;
  arguments.SetMaxSendMessageSize(64 * 1024 * 1024);
  return v1::CollisionService::NewStub(
      grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), arguments));
}

std::unique_ptr<grpc::ClientContext> context(const std::string& authorization = {}) {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + 10s);
  if (!authorization.empty()) c->AddMetadata("authorization", authorization);
  return c;
}

// One grpc.reflection.v1alpha ServerReflectionInfo call asking list_services, as raw bytes (so it
// needs no generated reflection code): the status, and the bytes of the first answer.
struct ReflectionReply {
  grpc::Status status;
  std::string bytes;
};

ReflectionReply list_services(const std::string& address, const std::string& authorization = {}) {
  grpc::GenericStub generic(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  auto call_context = context(authorization);
  grpc::CompletionQueue queue;
  auto call = generic.PrepareCall(
      call_context.get(), "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &queue);
  // One operation at a time, each waited for: the tags need not differ.
  const auto wait = [&queue] {
    void* tag = nullptr;
    bool ok = false;
    queue.Next(&tag, &ok);
    return ok;
  };
  ReflectionReply reply;
  call->StartCall(nullptr);
  wait();
  const std::string request("\x3a\x00", 2);  // field 7, list_services = ""
  grpc::Slice slice(request);
  call->Write(grpc::ByteBuffer(&slice, 1), nullptr);
  wait();
  call->WritesDone(nullptr);
  wait();
  grpc::ByteBuffer answer;
  call->Read(&answer, nullptr);
  if (wait()) {
    std::vector<grpc::Slice> slices;
    (void)answer.Dump(&slices);
    for (const auto& part : slices)
      reply.bytes.append(reinterpret_cast<const char*>(part.begin()), part.size());
  }
  call->Finish(&reply.status, nullptr);
  wait();
  queue.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (queue.Next(&tag, &ok)) {
  }
  return reply;
}

// Captures what the default logger writes while it lives.
class LogCapture {
 public:
  LogCapture() : sink_(std::make_shared<spdlog::sinks::ostream_sink_mt>(stream_)) {
    spdlog::default_logger()->sinks().push_back(sink_);
  }
  ~LogCapture() {
    auto& sinks = spdlog::default_logger()->sinks();
    sinks.erase(std::remove(sinks.begin(), sinks.end(), sink_), sinks.end());
  }
  std::string text() {
    spdlog::default_logger()->flush();
    return stream_.str();
  }

 private:
  std::ostringstream stream_;
  std::shared_ptr<spdlog::sinks::ostream_sink_mt> sink_;
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ServerHardening, RefusedAuthenticationIsLoggedWithPeerMethodAndReasonButNeverTheToken) {
  TempDir dir;
  const std::string token = "s3cret-token-never-logged";
  Daemon daemon(dir.file("c.db"), token);
  auto api = stub(daemon.address());
  LogCapture log;
  v1::ListJobsResponse listed;
  EXPECT_EQ(api->ListJobs(context().get(), {}, &listed).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  v1::Job job;
  v1::GetJobRequest get;
  get.set_job_id("x");
  EXPECT_EQ(api->GetJob(context("Bearer guessed-token-also-secret").get(), get, &job).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(api->ListJobs(context("Basic dXNlcjpwYXNz").get(), {}, &listed).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(api->ListJobs(context("Bearer " + token).get(), {}, &listed).ok());

  const std::string text = log.text();
  EXPECT_TRUE(contains(text, "authentication refused: peer ipv4:127.0.0.1:")) << text;
  EXPECT_TRUE(contains(text, "/fourpop.v1.CollisionService/ListJobs: no 'authorization' metadata"))
      << text;
  EXPECT_TRUE(
      contains(text, "/fourpop.v1.CollisionService/GetJob: the bearer token is not accepted"))
      << text;
  EXPECT_TRUE(contains(text, "is not 'Bearer <token>'")) << text;
  EXPECT_FALSE(contains(text, token)) << text;
  EXPECT_FALSE(contains(text, "guessed-token-also-secret")) << text;
  EXPECT_FALSE(contains(text, "dXNlcjpwYXNz")) << text;
}

TEST(ServerHardening, TheRefusalLogIsRateLimitedAndCountsWhatItDidNotPrint) {
  std::vector<std::string> lines;
  AuthRefusalLog log(3, 10s, [&](const std::string& line) { lines.push_back(line); });
  const auto t0 = AuthRefusalLog::Clock::time_point{} + 1h;
  for (int i = 0; i < 50; ++i)
    log.refused("ipv4:10.0.0.1:4000", "/m", "no 'authorization' metadata", t0 + 1ms * i);
  EXPECT_EQ(lines.size(), 3u);
  log.refused("ipv4:10.0.0.1:4000", "/m", "the bearer token is not accepted", t0 + 11s);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_TRUE(contains(lines[3], "47 more times")) << lines[3];
  EXPECT_TRUE(contains(lines[4], "not accepted")) << lines[4];
  EXPECT_EQ(log.total(), 51u);
  // Control characters and megabytes from the network never reach the log as they are.
  lines.clear();
  log.refused(std::string("ipv4:1.2.3.4:5\n") + std::string(100000, 'p'), "/m\x1b[31m", "why",
              t0 + 30s);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_LT(lines[0].size(), 400u);
  EXPECT_FALSE(contains(lines[0], "\n"));
  EXPECT_FALSE(contains(lines[0], "\x1b"));
}

TEST(ServerHardening, AHugeNameIsRefusedWithAShortMessageNamingTheField) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"), std::nullopt);
  auto api = stub(daemon.address());
  v1::SubmitCollisionRequest request;
  *request.mutable_spec() = api::to_proto(testing::tiny_spec());
  request.mutable_spec()->mutable_material()->set_preset(std::string(20000, 'p'));
  v1::SubmitCollisionResponse response;
  auto status = api->SubmitCollision(context().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_EQ(status.error_message().rfind("material.preset: ", 0), 0u) << status.error_message();
  EXPECT_LE(status.error_message().size(), kMaxErrorMessageBytes);

  request.mutable_spec()->mutable_material()->clear_preset();
  (*request.mutable_spec()->mutable_material()->mutable_overrides())[std::string(20000, 'o')] = 1;
  status = api->SubmitCollision(context().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(status.error_message().rfind("material.overrides: ", 0), 0u) << status.error_message();

  v1::QueryCatalogueRequest query;
  query.add_filters()->set_field(std::string(20000, 'f'));
  v1::QueryCatalogueResponse found;
  status = api->QueryCatalogue(context().get(), query, &found);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(status.error_message().rfind("filters[0].field: ", 0), 0u)
      << status.error_message().substr(0, 80);
  EXPECT_LE(status.error_message().size(), kMaxErrorMessageBytes);
}

TEST(ServerHardening, AMessageAboveTheReceiveLimitIsRefusedNamingTheLimit) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"), std::nullopt);
  auto api = stub(daemon.address());
  v1::SubmitCollisionRequest request;
  *request.mutable_spec() = api::to_proto(testing::tiny_spec());
  request.mutable_spec()->mutable_material()->set_preset(std::string(6 * 1024 * 1024, 'p'));
  v1::SubmitCollisionResponse response;
  const auto status = api->SubmitCollision(context().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_TRUE(contains(status.error_message(), "4194304")) << status.error_message();
}

TEST(ServerHardening, NanFilterBoundsAreRefusedAndInfinitiesAreOpenEnds) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"), std::nullopt);
  auto api = stub(daemon.address());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  v1::QueryCatalogueRequest query;
  v1::QueryCatalogueResponse found;
  auto* filter = query.add_filters();
  filter->set_field("velocity_mps");
  filter->set_min(nan);
  auto status = api->QueryCatalogue(context().get(), query, &found);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(contains(status.error_message(), "filters[0].min")) << status.error_message();
  EXPECT_TRUE(contains(status.error_message(), "NaN")) << status.error_message();
  filter->set_min(inf);
  status = api->QueryCatalogue(context().get(), query, &found);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  filter->set_min(-inf);
  filter->set_max(inf);
  status = api->QueryCatalogue(context().get(), query, &found);
  EXPECT_TRUE(status.ok()) << status.error_message();
}

// Reflection answered without a token on plain TCP while TLS (the metadata processor) asked for
// one: with a token configured it is now required for reflection as for every CollisionService
// call, on any transport; only the health service needs none.
TEST(ServerHardening, ReflectionNeedsTheTokenWhenOneIsConfigured) {
  TempDir dir;
  const std::string token = "reflection-token";
  {
    Daemon daemon(dir.file("c.db"), token);
    LogCapture log;
    const auto refused = list_services(daemon.address());
    EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::UNAUTHENTICATED)
        << refused.status.error_message();
    EXPECT_FALSE(contains(refused.bytes, "fourpop.v1.CollisionService"));
    EXPECT_EQ(list_services(daemon.address(), "Bearer wrong").status.error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_TRUE(contains(log.text(),
                         "/grpc.reflection.v1alpha.ServerReflection/"
                         "ServerReflectionInfo: no 'authorization' metadata"))
        << log.text();
    const auto answered = list_services(daemon.address(), "Bearer " + token);
    EXPECT_TRUE(answered.status.ok()) << answered.status.error_message();
    EXPECT_TRUE(contains(answered.bytes, "fourpop.v1.CollisionService")) << answered.bytes;
  }
  Daemon open_daemon(dir.file("d.db"), std::nullopt);
  const auto open = list_services(open_daemon.address());
  EXPECT_TRUE(open.status.ok()) << open.status.error_message();
  EXPECT_TRUE(contains(open.bytes, "fourpop.v1.CollisionService")) << open.bytes;
}

// About 1,000 filters made SQLite give up ("Expression tree is too large"): INTERNAL. The number
// of filters (and of class names) is capped with an INVALID_ARGUMENT that names the limit.
TEST(ServerHardening, TooManyFiltersAreRefusedNamingTheLimit) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"), std::nullopt);
  auto api = stub(daemon.address());
  v1::QueryCatalogueRequest query;
  v1::QueryCatalogueResponse found;
  for (int i = 0; i < 64; ++i) {
    auto* filter = query.add_filters();
    filter->set_field("velocity_mps");
    filter->set_min(0.0);
  }
  auto status = api->QueryCatalogue(context().get(), query, &found);
  EXPECT_TRUE(status.ok()) << status.error_message();
  for (int i = 64; i < 1000; ++i) *query.add_filters() = query.filters(0);
  status = api->QueryCatalogue(context().get(), query, &found);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_EQ(status.error_message().rfind("filters: ", 0), 0u) << status.error_message();
  EXPECT_TRUE(contains(status.error_message(), "at most 64")) << status.error_message();
  EXPECT_TRUE(contains(status.error_message(), "1000")) << status.error_message();

  query.clear_filters();
  for (int i = 0; i < 40000; ++i) query.add_broad(v1::FRAGMENTATION);
  status = api->QueryCatalogue(context().get(), query, &found);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_EQ(status.error_message().rfind("broad: ", 0), 0u) << status.error_message();
}

// Each open WatchJob holds a server thread, and there was no limit: at 1,000 streams ListJobs
// took 6 s, at 2,000 the catalogue reported "database is locked". Open watches are capped per
// daemon and per client address (defaults 256 and 64); the excess is refused with
// RESOURCE_EXHAUSTED naming the limit and its flag, and a closed watch makes room again.
TEST(ServerHardening, OpenWatchesAreCappedPerClientAddress) {
  TempDir dir;
  Daemon daemon(dir.file("c.db"), std::nullopt);
  auto api = stub(daemon.address());
  v1::SubmitCollisionRequest submit;
  *submit.mutable_spec() = api::to_proto(testing::tiny_spec());
  v1::SubmitCollisionResponse submitted;
  ASSERT_TRUE(api->SubmitCollision(context().get(), submit, &submitted).ok());
  v1::WatchJobRequest watch;  // the job stays QUEUED (no worker runs), so each watch stays open
  watch.set_job_id(submitted.job().id());

  std::vector<std::unique_ptr<grpc::ClientContext>> calls;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::Job>>> streams;
  const auto open = [&] {
    calls.push_back(context());
    streams.push_back(api->WatchJob(calls.back().get(), watch));
    v1::Job first;
    return streams.back()->Read(&first);  // an open watch sends the job at once
  };
  const auto close_all = [&] {
    for (auto& call : calls) call->TryCancel();
    for (auto& stream : streams) (void)stream->Finish();
    calls.clear();
    streams.clear();
  };
  for (int i = 0; i < 64; ++i) ASSERT_TRUE(open()) << "watch " << i;
  EXPECT_FALSE(open());
  const grpc::Status refused = streams.back()->Finish();
  streams.pop_back();
  calls.pop_back();
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
  EXPECT_TRUE(contains(refused.error_message(), "64 open watches")) << refused.error_message();
  EXPECT_TRUE(contains(refused.error_message(), "--max-watches-per-peer"))
      << refused.error_message();
  // Other calls are still served while the watches are open.
  v1::ListJobsResponse listed;
  EXPECT_TRUE(api->ListJobs(context().get(), {}, &listed).ok());

  calls.front()->TryCancel();
  (void)streams.front()->Finish();
  calls.erase(calls.begin());
  streams.erase(streams.begin());
  EXPECT_TRUE(testing::eventually([&] {
    if (open()) return true;
    (void)streams.back()->Finish();
    streams.pop_back();
    calls.pop_back();
    return false;
  }));
  close_all();
}

// The daemon's own reflection answers what grpcurl-like tools ask: the services, and a symbol's
// file with the files it imports, each file once per stream.
TEST(ServerHardening, ReflectionAnswersWithTheApiDescriptors) {
  TokenCheck open_check(std::nullopt);
  ReflectionService service(open_check, {"fourpop.v1.CollisionService"});
  std::set<std::string> sent;
  reflection::ServerReflectionRequest request;
  request.set_file_containing_symbol("fourpop.v1.CollisionService");
  auto response = service.answer(request, sent);
  ASSERT_TRUE(response.has_file_descriptor_response()) << response.DebugString().substr(0, 400);
  std::set<std::string> files;
  for (const auto& bytes : response.file_descriptor_response().file_descriptor_proto()) {
    google::protobuf::FileDescriptorProto file;
    ASSERT_TRUE(file.ParseFromString(bytes));
    files.insert(file.name());
  }
  EXPECT_TRUE(files.count("fourpop/v1/service.proto"));
  EXPECT_TRUE(files.count("fourpop/v1/collision.proto"));
  request.set_file_containing_symbol("fourpop.v1.Outcome");
  response = service.answer(request, sent);
  ASSERT_TRUE(response.has_file_descriptor_response());
  EXPECT_EQ(response.file_descriptor_response().file_descriptor_proto_size(), 1);
  request.set_file_containing_symbol("no.such.Symbol");
  response = service.answer(request, sent);
  ASSERT_TRUE(response.has_error_response());
  EXPECT_EQ(response.error_response().error_code(), int(grpc::StatusCode::NOT_FOUND));
  request.set_list_services("");
  response = service.answer(request, sent);
  ASSERT_EQ(response.list_services_response().service_size(), 1);
  EXPECT_EQ(response.list_services_response().service(0).name(), "fourpop.v1.CollisionService");
}

}  // namespace
}  // namespace fourpop::server
