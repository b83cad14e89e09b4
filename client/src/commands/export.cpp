// fourpop export: every matching outcome record, all pages, as CSV rows or JSON lines.
#include <cstdio>
#include <fstream>
#include <memory>

#include "commands/commands.hpp"
#include "numbers.hpp"
#include "outcome_format.hpp"
#include "query_flags.hpp"

namespace fourpop::client {

Command add_export_command(CLI::App& parent, Context& context) {
  struct Options {
    QueryFlags query;
    std::string output;
    std::uint32_t page_size = 200;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(
      "export",
      "Write every matching outcome record (all pages): --format csv (default; one "
      "flat row per outcome) or jsonl (the whole protobuf JSON record per line, "
      "fragments included)");
  add_query_flags(*command, options->query);
  command->add_option("--output,-o", options->output, "file to write (default stdout)");
  command->add_option("--page-size", options->page_size, "records fetched per call (1-1000)")
      ->default_val(200)
      ->transform(decimal_integer())
      ->check(CLI::Range(1, 1000));

  return {command, [options, &context]() -> int {
            const Format format = context.format(Format::csv);
            if (format != Format::csv && format != Format::jsonl)
              throw CommandError(ExitCode::usage, "export writes --format csv or jsonl");
            v1::QueryCatalogueRequest request = build_query(options->query);
            request.set_page_size(options->page_size);
            request.set_include_fragments(format == Format::jsonl);

            // A file is written under a temporary name and renamed at the end, so a failed
            // export never leaves a truncated file that looks complete.
            const std::string partial = options->output + ".partial";
            std::ofstream file;
            if (!options->output.empty()) {
              file.open(partial, std::ios::binary | std::ios::trunc);
              if (!file) throw CommandError(ExitCode::failure, "cannot write '" + partial + "'");
            }
            std::ostream& out = options->output.empty() ? context.streams.out : file;
            Connection connection(context.connection);
            std::size_t written = 0;
            try {
              if (format == Format::csv) write_csv_row(out, outcome_csv_header());
              do {
                auto call = connection.context();
                v1::QueryCatalogueResponse response;
                connection.check(connection.stub().QueryCatalogue(call.get(), request, &response),
                                 "querying the catalogue");
                for (const auto& entry : response.entries()) {
                  if (!entry.has_outcome()) continue;
                  if (format == Format::csv)
                    write_csv_row(out, outcome_csv_row(entry.outcome()));
                  else
                    out << json_text(entry.outcome(), false) << '\n';
                  ++written;
                }
                request.set_page_token(response.next_page_token());
              } while (!request.page_token().empty());
              out.flush();
              if (!out) throw CommandError(ExitCode::failure, "writing the export failed");
            } catch (...) {
              if (!options->output.empty()) {
                file.close();
                std::remove(partial.c_str());
              }
              throw;
            }
            if (!options->output.empty()) {
              file.close();
              if (std::rename(partial.c_str(), options->output.c_str()) != 0)
                throw CommandError(ExitCode::failure,
                                   "cannot rename '" + partial + "' to '" + options->output + "'");
            }
            context.streams.err << "fourpop: exported " << written << " outcome records"
                                << (options->output.empty() ? "" : " to " + options->output)
                                << '\n';
            return 0;
          }};
}

}  // namespace fourpop::client
