// fourpop list: jobs, optionally by state or sweep, a page at a time (or --all pages).
#include <memory>

#include "commands/commands.hpp"
#include "job_format.hpp"
#include "numbers.hpp"
#include "query_flags.hpp"

namespace fourpop::client {

Command add_list_command(CLI::App& parent, Context& context) {
  struct Options {
    std::vector<std::string> states;
    std::string sweep_id;
    std::uint32_t page_size = 50;
    std::string page_token;
    bool all = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command =
      parent.add_subcommand("list", "List jobs, a page at a time (--all for every page)");
  command
      ->add_option("--state", options->states,
                   "only these states: QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED (repeatable)")
      ->delimiter(',');
  command->add_option("--sweep", options->sweep_id, "only the jobs of this sweep");
  command->add_option("--page-size", options->page_size, "jobs per page (1-1000)")
      ->default_val(50)
      ->transform(decimal_integer())
      ->check(CLI::Range(1, 1000));
  command->add_option("--page-token", options->page_token, "continue from a previous page");
  command->add_flag("--all", options->all, "follow every page");

  return {command, [options, &context]() -> int {
            v1::ListJobsRequest request;
            for (const auto& state : options->states) request.add_states(parse_job_state(state));
            request.set_sweep_id(options->sweep_id);
            request.set_page_size(options->page_size);
            request.set_page_token(options->page_token);
            Connection connection(context.connection);
            std::vector<v1::Job> jobs;
            std::string next;
            do {
              auto call = connection.context();
              v1::ListJobsResponse response;
              connection.check(connection.stub().ListJobs(call.get(), request, &response),
                               "listing jobs");
              jobs.insert(jobs.end(), response.jobs().begin(), response.jobs().end());
              next = response.next_page_token();
              request.set_page_token(next);
            } while (options->all && !next.empty());
            print_jobs(context.streams.out, jobs, context.format());
            if (!next.empty())
              context.streams.err << "fourpop: more jobs: add --page-token " << next
                                  << " (or --all)\n";
            return 0;
          }};
}

}  // namespace fourpop::client
