// fourpop submit: queue one collision; --wait follows it and prints its outcome.
#include <memory>

#include "commands/commands.hpp"
#include "job_format.hpp"
#include "job_watch.hpp"
#include "numbers.hpp"
#include "outcome_format.hpp"
#include "spec_flags.hpp"

namespace fourpop::client {

Command add_submit_command(CLI::App& parent, Context& context) {
  struct Options {
    SpecFlags spec;
    int priority = 0;
    bool wait = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(
      "submit",
      "Queue one collision on fourpopd (spec file and/or flags); --wait follows it and "
      "prints its outcome record");
  add_spec_flags(*command, options->spec);
  command->add_option("--priority", options->priority, "higher runs first (default 0)")
      ->transform(decimal_integer());
  command->add_flag("--wait", options->wait,
                    "watch the job (progress on stderr) and print its outcome when it finishes");

  return {command, [options, &context]() -> int {
            v1::SubmitCollisionRequest request;
            *request.mutable_spec() = build_spec(options->spec);
            request.set_priority(options->priority);
            Connection connection(context.connection);
            auto call = connection.context();
            v1::SubmitCollisionResponse response;
            connection.check(connection.stub().SubmitCollision(call.get(), request, &response),
                             "submitting the collision");
            const v1::Job& job = response.job();
            auto& err = context.streams.err;
            if (response.duplicate())
              err << "fourpop: an identical spec was already submitted: job " << job.id() << " ("
                  << v1::JobState_Name(job.state()) << ")\n";
            if (!options->wait) {
              print_job(context.streams.out, job, context.format());
              return 0;
            }
            if (!response.duplicate()) err << "fourpop: submitted job " << job.id() << '\n';
            const v1::Job finished =
                follow_job(connection, context, job.id(), {err, context.streams.err_is_tty, false});
            require_success(finished);
            v1::GetOutcomeRequest get;
            get.set_job_id(job.id());
            v1::Outcome outcome;
            auto outcome_call = connection.context();
            connection.check(connection.stub().GetOutcome(outcome_call.get(), get, &outcome),
                             "reading the outcome of job " + job.id());
            print_outcome(context.streams.out, outcome, context.format());
            return 0;
          }};
}

}  // namespace fourpop::client
