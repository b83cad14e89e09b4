#pragma once
// Test support for the tests that drive a running fourpopd over gRPC (plaintext, loopback): the
// few calls they make, each with a deadline, so that a daemon that hangs fails the test instead
// of blocking it.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fourpop/api/convert.hpp"
#include "fourpop/v1/service.grpc.pb.h"
#include "support/fixtures.hpp"

namespace fourpop::testing {

class DaemonClient {
 public:
  explicit DaemonClient(int port)
      : stub_(v1::CollisionService::NewStub(grpc::CreateChannel(
            "127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials()))) {}

  // Waits until the daemon answers a call.
  bool wait_up(std::chrono::seconds timeout = std::chrono::seconds(30)) {
    return eventually(
        [&] {
          grpc::ClientContext context;
          context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(500));
          v1::ListJobsResponse listed;
          return stub_->ListJobs(&context, {}, &listed).ok();
        },
        timeout);
  }

  // The spec without its numerics (the daemon's defaults apply), or with just `numerics`.
  std::string submit(const CollisionSpec& spec, const v1::Numerics* numerics = nullptr) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::SubmitCollisionRequest request;
    *request.mutable_spec() = api::to_proto(spec);
    request.mutable_spec()->clear_numerics();
    if (numerics) *request.mutable_spec()->mutable_numerics() = *numerics;
    v1::SubmitCollisionResponse response;
    const auto status = stub_->SubmitCollision(&context, request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response.job().id();
  }

  // A sweep of `base` (without its numerics) over the velocities; the job ids in grid order.
  std::vector<std::string> sweep(const CollisionSpec& base, const std::vector<double>& velocities) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::SubmitSweepRequest request;
    *request.mutable_base() = api::to_proto(base);
    request.mutable_base()->clear_numerics();
    for (double v : velocities) request.mutable_grid()->add_velocity_mps(v);
    v1::SubmitSweepResponse response;
    const auto status = stub_->SubmitSweep(&context, request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    std::vector<std::string> ids;
    for (const auto& job : response.jobs()) ids.push_back(job.id());
    return ids;
  }

  // The job as the daemon reports it (state JOB_STATE_UNSPECIFIED when the call fails).
  v1::Job job(const std::string& id) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    v1::GetJobRequest request;
    request.set_job_id(id);
    v1::Job job;
    if (!stub_->GetJob(&context, request, &job).ok()) return {};
    return job;
  }
  v1::JobState state(const std::string& id) { return job(id).state(); }

  // The job's outcome, or nothing when the call fails (no outcome yet, or no such job).
  std::optional<v1::Outcome> outcome(const std::string& id) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    v1::GetOutcomeRequest request;
    request.set_job_id(id);
    v1::Outcome outcome;
    if (!stub_->GetOutcome(&context, request, &outcome).ok()) return std::nullopt;
    return outcome;
  }

 private:
  std::unique_ptr<v1::CollisionService::Stub> stub_;
};

}  // namespace fourpop::testing
