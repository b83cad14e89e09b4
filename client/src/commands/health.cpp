// fourpop health: is fourpopd up and serving? The project's own probe (no grpc_health_probe on
// Debian 12, docs/toolchain.md).
#include <chrono>
#include <memory>

#include "commands/commands.hpp"
#include "health_check.hpp"
#include "outcome_format.hpp"

namespace fourpop::client {

Command add_health_command(CLI::App& parent, Context& context) {
  auto service = std::make_shared<std::string>();
  CLI::App* command = parent.add_subcommand(
      "health",
      "Check that fourpopd answers and serves (gRPC health check; exit 0 serving, 1 "
      "not serving, 5 unreachable)");
  command->add_option("--service", *service,
                      "service to ask about (default: the whole server; e.g. "
                      "fourpop.v1.CollisionService)");
  return {
      command, [service, &context]() -> int {
        Connection connection(context.connection);
        const auto started = std::chrono::steady_clock::now();
        auto call = connection.context();
        ServingStatus serving = ServingStatus::unknown;
        grpc::Status status = check_health(connection.channel(), *call, *service, serving);
        std::string method = "grpc.health.v1";
        if (status.error_code() == grpc::StatusCode::UNIMPLEMENTED) {
          // A daemon without the health service still proves it is up by answering a call.
          auto list_call = connection.context();
          v1::ListJobsRequest request;
          request.set_page_size(1);
          v1::ListJobsResponse response;
          status = connection.stub().ListJobs(list_call.get(), request, &response);
          serving = ServingStatus::serving;
          method = "ListJobs";
        }
        connection.check(status, "the health check");
        const double latency_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
                .count();
        auto& out = context.streams.out;
        const Format format = context.format();
        if (format == Format::json || format == Format::jsonl) {
          out << "{\"server\":\"" << connection.server() << "\",\"status\":\""
              << serving_status_name(serving) << "\",\"latency_ms\":" << exact(latency_ms)
              << ",\"method\":\"" << method << "\"}\n";
        } else if (format == Format::csv) {
          write_csv_row(out, {"server", "status", "latency_ms", "method"});
          write_csv_row(
              out, {connection.server(), serving_status_name(serving), exact(latency_ms), method});
        } else {
          out << "fourpopd at " << connection.server() << ": " << serving_status_name(serving)
              << " (" << readable(latency_ms) << " ms, " << method << ")\n";
        }
        return serving == ServingStatus::serving ? 0 : as_int(ExitCode::failure);
      }};
}

}  // namespace fourpop::client
