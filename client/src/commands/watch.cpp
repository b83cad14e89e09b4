// fourpop watch JOB: follow a job live until it finishes (Ctrl-C stops watching, not the job).
#include <memory>

#include "commands/commands.hpp"
#include "job_format.hpp"
#include "job_watch.hpp"

namespace fourpop::client {

Command add_watch_command(CLI::App& parent, Context& context) {
  auto job_id = std::make_shared<std::string>();
  CLI::App* command = parent.add_subcommand(
      "watch",
      "Follow a job until it finishes: a live progress bar on a terminal (sim time / end "
      "time, %, step, particles, ETA), plain lines otherwise; json/jsonl print every "
      "update as a line of Job JSON. Ctrl-C stops watching; the job keeps running. Exit "
      "code: 0 succeeded, 1 failed, 6 cancelled");
  command->add_option("job", *job_id, "job id")->required();
  return {command, [job_id, &context]() -> int {
            Connection connection(context.connection);
            const Format format = context.format();
            const bool json = format == Format::json || format == Format::jsonl;
            const v1::Job job =
                follow_job(connection, context, *job_id,
                           {context.streams.out, context.streams.out_is_tty && !json, json});
            require_success(job);
            return 0;
          }};
}

}  // namespace fourpop::client
