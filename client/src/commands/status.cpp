// fourpop status JOB: one job's state and progress.
#include <memory>

#include "commands/commands.hpp"
#include "job_format.hpp"

namespace fourpop::client {

Command add_status_command(CLI::App& parent, Context& context) {
  auto job_id = std::make_shared<std::string>();
  CLI::App* command = parent.add_subcommand("status", "Show one job's state and progress");
  command->add_option("job", *job_id, "job id")->required();
  return {command, [job_id, &context]() -> int {
            Connection connection(context.connection);
            auto call = connection.context();
            v1::GetJobRequest request;
            request.set_job_id(*job_id);
            v1::Job job;
            connection.check(connection.stub().GetJob(call.get(), request, &job),
                             "reading job " + *job_id);
            print_job(context.streams.out, job, context.format());
            return 0;
          }};
}

}  // namespace fourpop::client
