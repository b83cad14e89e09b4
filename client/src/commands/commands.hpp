#pragma once
// One function per subcommand (one file each): it registers the subcommand's flags on the
// parent and returns what runs it once parsing succeeded.
#include <CLI/CLI.hpp>
#include <functional>

#include "context.hpp"

namespace fourpop::client {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // returns the exit code or throws CommandError / SpecError
};

Command add_submit_command(CLI::App& parent, Context& context);
Command add_sweep_command(CLI::App& parent, Context& context);
Command add_status_command(CLI::App& parent, Context& context);
Command add_watch_command(CLI::App& parent, Context& context);
Command add_cancel_command(CLI::App& parent, Context& context);
Command add_list_command(CLI::App& parent, Context& context);
Command add_show_command(CLI::App& parent, Context& context);
Command add_query_command(CLI::App& parent, Context& context);
Command add_export_command(CLI::App& parent, Context& context);
Command add_health_command(CLI::App& parent, Context& context);
Command add_run_command(CLI::App& parent, Context& context);
Command add_render_command(CLI::App& parent, Context& context);
Command add_analyse_command(CLI::App& parent, Context& context);
Command add_predict_command(CLI::App& parent, Context& context);
Command add_report_command(CLI::App& parent, Context& context);

}  // namespace fourpop::client
