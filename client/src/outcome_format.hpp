#pragma once
// How an outcome record (fourpop.v1.Outcome) is shown: a readable four-population table, one
// flat CSV row, or protobuf JSON.
#include <ostream>
#include <string>
#include <vector>

#include "fourpop/v1/collision.pb.h"
#include "output.hpp"

namespace fourpop::client {

// One line: bodies, v0, b, Δx, end time.
std::string describe_spec(const v1::CollisionSpec& spec);

// The four-population table, then classification, power-law fit, energy budget (centre-of-mass
// and lab frames), mass transfer, initial bodies, diagnostics and provenance.
void print_outcome_table(std::ostream& out, const v1::Outcome& outcome);

// Flat columns: the exported columns of the outcome column table (fourpop/api/outcome_columns.hpp),
// in its order: job id, spec parameters, then the outcome quantities. Most names are the
// catalogue's (velocity_mps, largest_mass_kg, kappa); the table names the exceptions
// (fit_r_squared, broad, guttler, initial_energy_j, ...).
std::vector<std::string> outcome_csv_header();
std::vector<std::string> outcome_csv_row(const v1::Outcome& outcome);

// The coagulation table (fourpop/api/coag_columns.hpp, docs/analysis.md): its header and one
// outcome's row, cells formatted as in outcome_csv_row.
std::vector<std::string> coag_csv_header();
std::vector<std::string> coag_csv_row(const v1::Outcome& outcome);

// Protobuf JSON (snake_case names) without a trailing newline; pretty = indented.
std::string json_text(const google::protobuf::Message& message, bool pretty);

// Prints one outcome in `format` (table, json pretty, jsonl one line, csv header + row).
void print_outcome(std::ostream& out, const v1::Outcome& outcome, Format format);

}  // namespace fourpop::client
