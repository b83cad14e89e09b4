#pragma once
// `fourpop report`: the figures of a sweep (docs/cli.md, "report"), as PNG with the CSV behind
// each, from outcome records: the four populations' mass fractions, the filling factors, the
// energies against the swept parameter, and each power-law population's cumulative mass
// distribution with its fit. The seed paper's figures of its velocity study, for any sweep.
#include <string>
#include <vector>

#include "fourpop/v1/collision.pb.h"

namespace fourpop::client::report {

// The spec parameters a report can be drawn against (the specs' number columns of the outcome
// column table): velocity_mps, impact_parameter_m, target_radius_m, ...
std::vector<std::string> report_parameters();

// Writes the figures and their CSVs for `outcomes` into `directory` (created if missing) against
// `parameter`, and returns the paths written. Throws CommandError(usage) for an unknown
// parameter or no outcome, std::runtime_error when a file cannot be written.
std::vector<std::string> write_report(const std::vector<v1::Outcome>& outcomes,
                                      const std::string& parameter, const std::string& directory);

}  // namespace fourpop::client::report
