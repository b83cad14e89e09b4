// fourpop query: search the outcome catalogue by ranges, classes and states.
#include <memory>

#include "commands/commands.hpp"
#include "numbers.hpp"
#include "outcome_format.hpp"
#include "query_flags.hpp"

namespace fourpop::client {
namespace {

void print_entries_table(std::ostream& out, const std::vector<v1::CatalogueEntry>& entries) {
  TextTable table({"job", "state", "v0 m/s", "r_t m", "φ_t", "r_p m", "φ_p", "b m", "broad",
                   "Güttler", "settled", "stop", "m1 kg", "m2 kg", "m_pw kg", "m_sr kg", "κ"},
                  {false, false, true, true, true, true, true, true, false, false, false, false,
                   true, true, true, true, true});
  for (const auto& entry : entries) {
    const auto& s = entry.job().spec();
    std::vector<std::string> row{entry.job().id(),
                                 v1::JobState_Name(entry.job().state()),
                                 readable(s.velocity_mps()),
                                 readable(s.target().radius_m()),
                                 readable(s.target().filling_factor()),
                                 readable(s.projectile().radius_m()),
                                 readable(s.projectile().filling_factor()),
                                 readable(s.impact_parameter_m())};
    if (entry.has_outcome()) {
      const auto& o = entry.outcome();
      for (auto& cell : std::vector<std::string>{
               v1::BroadClass_Name(o.classification().broad()),
               v1::GuttlerType_Name(o.classification().guttler()), o.settled() ? "yes" : "no",
               v1::StopReason_Name(o.stop_reason()), readable(o.largest().mass_kg()),
               readable(o.second().mass_kg()), readable(o.power_law().mass_kg()),
               readable(o.sub_resolution().mass_kg()),
               o.power_law_fit().valid() ? readable(o.power_law_fit().kappa()) : "-"})
        row.push_back(std::move(cell));
    }
    table.add_row(std::move(row));
  }
  table.print(out);
}

}  // namespace

Command add_query_command(CLI::App& parent, Context& context) {
  struct Options {
    QueryFlags query;
    std::uint32_t limit = 50;
    std::string page_token;
    bool all = false;
    bool fragments = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(
      "query",
      "Search the outcome catalogue: --filter FIELD=MIN:MAX ranges, --class, --guttler, "
      "--state, --order-by/--desc, paging");
  add_query_flags(*command, options->query);
  command->add_option("--limit", options->limit, "entries per page (1-1000)")
      ->default_val(50)
      ->transform(decimal_integer())
      ->check(CLI::Range(1, 1000));
  command->add_option("--page-token", options->page_token, "continue from a previous page");
  command->add_flag("--all", options->all, "follow every page");
  command->add_flag("--fragments", options->fragments, "include every fragment (json/jsonl)");

  return {command, [options, &context]() -> int {
            v1::QueryCatalogueRequest request = build_query(options->query);
            request.set_page_size(options->limit);
            request.set_page_token(options->page_token);
            request.set_include_fragments(options->fragments);
            Connection connection(context.connection);
            v1::QueryCatalogueResponse merged;
            do {
              auto call = connection.context();
              v1::QueryCatalogueResponse response;
              connection.check(connection.stub().QueryCatalogue(call.get(), request, &response),
                               "querying the catalogue");
              for (auto& entry : *response.mutable_entries())
                *merged.add_entries() = std::move(entry);
              merged.set_total(response.total());
              merged.set_next_page_token(response.next_page_token());
              request.set_page_token(response.next_page_token());
            } while (options->all && !merged.next_page_token().empty());

            auto& out = context.streams.out;
            const std::vector<v1::CatalogueEntry> entries(merged.entries().begin(),
                                                          merged.entries().end());
            std::size_t without_outcome = 0;
            switch (context.format()) {
              case Format::table:
                print_entries_table(out, entries);
                break;
              case Format::json:
                out << json_text(merged, true) << '\n';
                break;
              case Format::jsonl:
                for (const auto& entry : entries) out << json_text(entry, false) << '\n';
                break;
              case Format::csv:
                write_csv_row(out, outcome_csv_header());
                for (const auto& entry : entries) {
                  if (entry.has_outcome())
                    write_csv_row(out, outcome_csv_row(entry.outcome()));
                  else
                    ++without_outcome;
                }
                break;
            }
            auto& err = context.streams.err;
            err << "fourpop: " << entries.size() << " of " << merged.total() << " matching entries";
            if (without_outcome)
              err << " (" << without_outcome << " without an outcome left out of the CSV)";
            err << '\n';
            if (!merged.next_page_token().empty())
              err << "fourpop: more entries: add --page-token " << merged.next_page_token()
                  << " (or --all)\n";
            return 0;
          }};
}

}  // namespace fourpop::client
