// fourpop show JOB: the four-population outcome record of a finished job.
#include <memory>

#include "commands/commands.hpp"
#include "outcome_format.hpp"

namespace fourpop::client {

Command add_show_command(CLI::App& parent, Context& context) {
  auto job_id = std::make_shared<std::string>();
  CLI::App* command = parent.add_subcommand(
      "show",
      "Print the outcome record of a succeeded job (table, json = protobuf JSON of "
      "fourpop.v1.Outcome, jsonl, csv)");
  command->add_option("job", *job_id, "job id")->required();
  return {command, [job_id, &context]() -> int {
            Connection connection(context.connection);
            auto call = connection.context();
            v1::GetOutcomeRequest request;
            request.set_job_id(*job_id);
            v1::Outcome outcome;
            connection.check(connection.stub().GetOutcome(call.get(), request, &outcome),
                             "reading the outcome of job " + *job_id);
            print_outcome(context.streams.out, outcome, context.format());
            return 0;
          }};
}

}  // namespace fourpop::client
