// fourpop cancel JOB
#include <memory>

#include "commands/commands.hpp"
#include "job_format.hpp"

namespace fourpop::client {

Command add_cancel_command(CLI::App& parent, Context& context) {
  auto job_id = std::make_shared<std::string>();
  CLI::App* command = parent.add_subcommand(
      "cancel", "Cancel a queued or running job (a running simulation stops within a second)");
  command->add_option("job", *job_id, "job id")->required();
  return {command, [job_id, &context]() -> int {
            Connection connection(context.connection);
            auto call = connection.context();
            v1::CancelJobRequest request;
            request.set_job_id(*job_id);
            v1::Job job;
            connection.check(connection.stub().CancelJob(call.get(), request, &job),
                             "cancelling job " + *job_id);
            print_job(context.streams.out, job, context.format());
            return 0;
          }};
}

}  // namespace fourpop::client
