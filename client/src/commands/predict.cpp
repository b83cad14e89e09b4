// fourpop predict: the outcome at a spec without running it, from the catalogue's settled
// outcomes (the daemon's PredictOutcome) or from an exported JSONL file (--from, local):
// fourpop/api/predict.hpp, docs/analysis.md §11.
#include "fourpop/api/predict.hpp"

#include <memory>
#include <optional>
#include <vector>

#include "commands/commands.hpp"
#include "fourpop/api/convert.hpp"
#include "numbers.hpp"
#include "outcome_format.hpp"
#include "outcome_records.hpp"
#include "spec_flags.hpp"

namespace fourpop::client {
namespace {

void print_prediction(std::ostream& out, const v1::PredictOutcomeResponse& p, Format format) {
  switch (format) {
    case Format::json:
      out << json_text(p, true) << '\n';
      return;
    case Format::jsonl:
      out << json_text(p, false) << '\n';
      return;
    case Format::csv:
      write_csv_row(out, {"name", "value"});
      for (const auto& q : p.predicted()) write_csv_row(out, {q.name(), exact(q.value())});
      return;
    case Format::table:
      break;
  }
  out << "reach     " << v1::PredictionReach_Name(p.reach()) << "\n"
      << "how       " << p.reason() << "\n"
      << "distance  |ln(v/v_nearest)| = " << readable(p.log_velocity_distance()) << "\n";
  for (const auto& o : p.nearest())
    out << "from      v " << readable(o.spec().velocity_mps()) << " m/s, "
        << v1::BroadClass_Name(o.classification().broad())
        << (o.job_id().empty() ? "" : ", job " + o.job_id()) << ", code "
        << o.provenance().code_version() << "\n";
  if (p.predicted_size() == 0) return;
  TextTable table({"quantity", "value"}, {false, true});
  for (const auto& q : p.predicted()) table.add_row({q.name(), readable(q.value())});
  out << "\n";
  table.print(out);
}

}  // namespace

Command add_predict_command(CLI::App& parent, Context& context) {
  struct Options {
    SpecFlags spec;
    std::optional<double> reach;
    std::string from;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(
      "predict",
      "The outcome at a spec without running it: the stored outcome if it was simulated, else "
      "the coagulation table's quantities interpolated in ln v between the settled outcomes of "
      "otherwise equal specs (docs/analysis.md §11); from fourpopd, or --from an exported JSONL");
  add_spec_flags(*command, options->spec);
  command
      ->add_option("--reach", options->reach,
                   "how far beyond the simulated velocities to answer, |ln(v/v_nearest)| in "
                   "[0, 1] (default 0.18: 20 % in velocity)")
      ->transform(decimal_number());
  command->add_option("--from", options->from,
                      "answer locally from this JSONL file (fourpop export --format jsonl) "
                      "instead of asking fourpopd");

  return {command, [options, &context]() -> int {
            const v1::CollisionSpec message = build_spec(options->spec);
            const double reach = options->reach.value_or(api::kDefaultMaxLogVelocityDistance);
            v1::PredictOutcomeResponse prediction;
            if (!options->from.empty()) {
              const CollisionSpec spec = api::from_proto(message);
              validate_spec(spec);
              const std::vector<v1::Outcome> outcomes =
                  read_outcome_records(options->from, "--from");
              prediction = api::predict_outcome(spec, outcomes, reach);
            } else {
              v1::PredictOutcomeRequest request;
              *request.mutable_spec() = message;
              if (options->reach) request.set_max_log_velocity_distance(reach);
              Connection connection(context.connection);
              auto call = connection.context();
              connection.check(connection.stub().PredictOutcome(call.get(), request, &prediction),
                               "predicting the outcome");
            }
            if (prediction.reach() == v1::PREDICTION_OUT_OF_REACH) {
              context.streams.err << "fourpop: no prediction: " << prediction.reason() << '\n';
              return as_int(ExitCode::not_found);
            }
            print_prediction(context.streams.out, prediction, context.format());
            return 0;
          }};
}

}  // namespace fourpop::client
