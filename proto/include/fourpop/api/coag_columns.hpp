#pragma once
// The coagulation table (`fourpop export --format coag`, docs/analysis.md "The coagulation
// table"): one row per settled outcome, the collision's inputs and its four-population result in
// the form a dust-coagulation code consumes (mass fractions of the total mass, filling factors,
// the power law's κ and μ_pw, the largest fragment's growth m1/m_t), SI units, with the code
// version and the catalogue id of each row. One table of columns, each with its name, unit,
// meaning and how it is read from a v1::Outcome; docs/analysis.md documents every column and a
// test holds the two together (tests/unit/client_format_test.cpp).
#include <string>
#include <vector>

#include "fourpop/api/outcome_columns.hpp"
#include "fourpop/v1/collision.pb.h"

namespace fourpop::api {

struct CoagColumn {
  std::string name;  // the CSV header
  std::string unit;  // SI unit, "1" for a dimensionless number, "" for text
  std::function<CellValue(const v1::Outcome&)> get;
  bool result = false;  // an outcome quantity (true) or an input or label (false)
};

// Every column, in the order of the table.
const std::vector<CoagColumn>& coag_columns();

// Whether an outcome belongs in the table: settled (docs/model.md §8); an unsettled outcome's
// populations were still changing when the run stopped.
bool in_coag_table(const v1::Outcome& outcome);

}  // namespace fourpop::api
