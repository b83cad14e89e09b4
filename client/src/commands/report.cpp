// fourpop report: the figures of a sweep (PNG, and the CSV behind each) from fourpopd's catalogue
// (a sweep id, or query flags) or locally from an exported JSONL file: client/src/report/.
#include "report/report.hpp"

#include <memory>
#include <vector>

#include "commands/commands.hpp"
#include "outcome_records.hpp"
#include "query_flags.hpp"

namespace fourpop::client {
namespace {

// The outcomes of a sweep's succeeded jobs.
std::vector<v1::Outcome> sweep_outcomes(Connection& connection, const std::string& sweep) {
  std::vector<v1::Outcome> outcomes;
  v1::ListJobsRequest list;
  list.set_sweep_id(sweep);
  list.add_states(v1::SUCCEEDED);
  list.set_page_size(1000);
  do {
    auto call = connection.context();
    v1::ListJobsResponse page;
    connection.check(connection.stub().ListJobs(call.get(), list, &page),
                     "listing the jobs of sweep " + sweep);
    for (const v1::Job& job : page.jobs()) {
      v1::GetOutcomeRequest get;
      get.set_job_id(job.id());
      auto outcome_call = connection.context();
      v1::Outcome outcome;
      connection.check(connection.stub().GetOutcome(outcome_call.get(), get, &outcome),
                       "reading the outcome of job " + job.id());
      outcome.clear_fragments();
      outcomes.push_back(std::move(outcome));
    }
    list.set_page_token(page.next_page_token());
  } while (!list.page_token().empty());
  if (outcomes.empty())
    throw CommandError(ExitCode::not_found,
                       "sweep " + sweep + " has no succeeded job (fourpop list shows its jobs)");
  return outcomes;
}

// The outcomes of every succeeded job the query matches.
std::vector<v1::Outcome> queried_outcomes(Connection& connection, const QueryFlags& flags) {
  std::vector<v1::Outcome> outcomes;
  v1::QueryCatalogueRequest request = build_query(flags);
  request.set_page_size(200);
  do {
    auto call = connection.context();
    v1::QueryCatalogueResponse page;
    connection.check(connection.stub().QueryCatalogue(call.get(), request, &page),
                     "querying the catalogue");
    for (const auto& entry : page.entries())
      if (entry.has_outcome()) outcomes.push_back(entry.outcome());
    request.set_page_token(page.next_page_token());
  } while (!request.page_token().empty());
  return outcomes;
}

}  // namespace

Command add_report_command(CLI::App& parent, Context& context) {
  struct Options {
    QueryFlags query;
    std::string sweep;
    std::string from;
    std::string directory;
    std::string parameter = "velocity_mps";
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(
      "report",
      "Figures of a sweep as PNG, with the CSV behind each: the four populations' mass "
      "fractions, the filling factors, the energies against the swept parameter, and every "
      "power-law population's cumulative mass distribution with its fit; from fourpopd (--sweep "
      "or query flags) or --from an exported JSONL file");
  add_query_flags(*command, options->query);
  command->add_option("--sweep", options->sweep, "the outcomes of this sweep's jobs");
  command->add_option("--from", options->from,
                      "read the outcomes from this JSONL file (fourpop export --format jsonl) "
                      "instead of asking fourpopd");
  command->add_option("--output-dir,-o", options->directory, "directory for the PNG and CSV files")
      ->required();
  command
      ->add_option("--parameter", options->parameter,
                   "the spec parameter on the x axis (default velocity_mps; log axis where the "
                   "points span a decade)")
      ->check(CLI::IsMember(report::report_parameters()));

  return {command, [options, &context]() -> int {
            if (!options->sweep.empty() && !options->from.empty())
              throw CommandError(ExitCode::usage, "give --sweep or --from, not both");
            std::vector<v1::Outcome> outcomes;
            if (!options->from.empty()) {
              outcomes = read_outcome_records(options->from, "--from");
            } else {
              Connection connection(context.connection);
              outcomes = options->sweep.empty() ? queried_outcomes(connection, options->query)
                                                : sweep_outcomes(connection, options->sweep);
            }
            const std::vector<std::string> written =
                report::write_report(outcomes, options->parameter, options->directory);
            context.streams.err << "fourpop: report of " << outcomes.size()
                                << " outcomes: " << written.size() << " files in "
                                << options->directory << '\n';
            for (const std::string& path : written) context.streams.out << path << '\n';
            return 0;
          }};
}

}  // namespace fourpop::client
