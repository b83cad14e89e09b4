// fourpop export: every matching outcome record, all pages, as CSV rows or JSON lines, or the
// settled ones as the coagulation table (fourpop/api/coag_columns.hpp).
#include <memory>
#include <mutex>

#include "commands/commands.hpp"
#include "export_file.hpp"
#include "fourpop/api/coag_columns.hpp"
#include "interrupts.hpp"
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
      "flat row per outcome), jsonl (the whole protobuf JSON record per line, "
      "fragments included) or coag (one row per settled outcome: inputs, mass fractions, "
      "filling factors, power law and growth, for coagulation codes; docs/analysis.md)");
  add_query_flags(*command, options->query);
  command->add_option(
      "--output,-o", options->output,
      "file to write ('-' or none: standard output); a regular file is replaced only "
      "when the export succeeds, a device or FIFO is written as it is");
  command->add_option("--page-size", options->page_size, "records fetched per call (1-1000)")
      ->default_val(200)
      ->transform(decimal_integer())
      ->check(CLI::Range(1, 1000));

  return {command, [options, &context]() -> int {
            const bool coag = context.format_name == kCoagFormat;
            const Format format = coag ? Format::csv : context.format(Format::csv);
            if (format != Format::csv && format != Format::jsonl)
              throw CommandError(ExitCode::usage, "export writes --format csv, jsonl or coag");
            v1::QueryCatalogueRequest request = build_query(options->query);
            request.set_page_size(options->page_size);
            request.set_include_fragments(format == Format::jsonl);

            // Refused paths fail here, before the server is asked anything (export_file.hpp).
            ExportFile file(options->output, context.streams.out);
            std::ostream& out = file.stream();
            Connection connection(context.connection);
            // Ctrl-C cancels the call in flight, so the temporary is removed on the way out
            // rather than left behind by an abrupt exit. The state is shared with the handler,
            // which may still be running on the watcher thread as this scope ends.
            struct InFlight {
              std::mutex mutex;
              grpc::ClientContext* call = nullptr;
              bool interrupted = false;
            };
            auto in_flight = std::make_shared<InFlight>();
            InterruptScope interrupt(context.interrupts, [in_flight] {
              const std::lock_guard lock(in_flight->mutex);
              in_flight->interrupted = true;
              if (in_flight->call) in_flight->call->TryCancel();
            });
            std::size_t written = 0, unsettled = 0;
            if (coag)
              write_csv_row(out, coag_csv_header());
            else if (format == Format::csv)
              write_csv_row(out, outcome_csv_header());
            do {
              auto call = connection.context();
              {
                const std::lock_guard lock(in_flight->mutex);
                if (in_flight->interrupted)
                  throw CommandError(ExitCode::cancelled, "export interrupted");
                in_flight->call = call.get();
              }
              v1::QueryCatalogueResponse response;
              const grpc::Status status =
                  connection.stub().QueryCatalogue(call.get(), request, &response);
              {
                const std::lock_guard lock(in_flight->mutex);
                in_flight->call = nullptr;
                if (in_flight->interrupted)
                  throw CommandError(ExitCode::cancelled, "export interrupted");
              }
              connection.check(status, "querying the catalogue");
              for (const auto& entry : response.entries()) {
                if (!entry.has_outcome()) continue;
                if (coag && !api::in_coag_table(entry.outcome())) {
                  ++unsettled;
                  continue;
                }
                if (coag)
                  write_csv_row(out, coag_csv_row(entry.outcome()));
                else if (format == Format::csv)
                  write_csv_row(out, outcome_csv_row(entry.outcome()));
                else
                  out << json_text(entry.outcome(), false) << '\n';
                ++written;
              }
              request.set_page_token(response.next_page_token());
            } while (!request.page_token().empty());
            file.commit();
            context.streams.err << "fourpop: exported " << written << " outcome records";
            if (coag)
              context.streams.err << " (" << unsettled
                                  << " unsettled left out of the coagulation table)";
            context.streams.err << file.destination() << '\n';
            return 0;
          }};
}

}  // namespace fourpop::client
