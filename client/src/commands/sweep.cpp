// fourpop sweep: queue every combination of the listed parameter values around a base spec.
#include <memory>

#include "commands/commands.hpp"
#include "job_format.hpp"
#include "numbers.hpp"
#include "outcome_format.hpp"
#include "spec_flags.hpp"

namespace fourpop::client {

Command add_sweep_command(CLI::App& parent, Context& context) {
  struct Options {
    SpecFlags spec;
    std::vector<double> velocities, target_radii, projectile_radii, target_phis, projectile_phis,
        impact_parameters;
    int priority = 0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(
      "sweep",
      "Queue a grid of collisions: every combination of the listed values, the rest "
      "from the base spec (spec file and/or flags)");
  add_spec_flags(*command, options->spec);
  command->add_option("--velocities", options->velocities, "v0 values, m/s (e.g. 1,5,10)")
      ->delimiter(',')
      ->check(decimal_number());
  command->add_option("--target-radii", options->target_radii, "r_t values, m")
      ->delimiter(',')
      ->check(decimal_number());
  command->add_option("--projectile-radii", options->projectile_radii, "r_p values, m")
      ->delimiter(',')
      ->check(decimal_number());
  command->add_option("--target-phis", options->target_phis, "φ_t values")
      ->delimiter(',')
      ->check(decimal_number());
  command->add_option("--projectile-phis", options->projectile_phis, "φ_p values")
      ->delimiter(',')
      ->check(decimal_number());
  command->add_option("--impact-parameters", options->impact_parameters, "b values, m")
      ->delimiter(',')
      ->check(decimal_number());
  command->add_option("--priority", options->priority, "higher runs first (default 0)")
      ->transform(decimal_integer());

  return {command, [options, &context]() -> int {
            v1::SubmitSweepRequest request;
            *request.mutable_base() = build_spec(options->spec);
            auto* grid = request.mutable_grid();
            for (double v : options->velocities) grid->add_velocity_mps(v);
            for (double v : options->target_radii) grid->add_target_radius_m(v);
            for (double v : options->projectile_radii) grid->add_projectile_radius_m(v);
            for (double v : options->target_phis) grid->add_target_filling_factor(v);
            for (double v : options->projectile_phis) grid->add_projectile_filling_factor(v);
            for (double v : options->impact_parameters) grid->add_impact_parameter_m(v);
            request.set_priority(options->priority);

            Connection connection(context.connection);
            auto call = connection.context();
            v1::SubmitSweepResponse response;
            connection.check(connection.stub().SubmitSweep(call.get(), request, &response),
                             "submitting the sweep");
            const Format format = context.format();
            auto& out = context.streams.out;
            const std::vector<v1::Job> jobs(response.jobs().begin(), response.jobs().end());
            if (format == Format::json) {
              out << json_text(response, true) << '\n';
            } else {
              if (format == Format::table)
                out << "sweep " << response.sweep_id() << ": " << jobs.size() << " jobs\n";
              print_jobs(out, jobs, format);
            }
            context.streams.err << "fourpop: sweep " << response.sweep_id() << " queued "
                                << jobs.size() << " jobs\n";
            return 0;
          }};
}

}  // namespace fourpop::client
