#pragma once
// A double as decimal text, for messages and provenance: `digits` significant digits in the
// shortest of fixed and exponent form (printf's %g). 17 digits read back as the same double
// (provenance, invariant messages); 6 are what a person reads.
#include <sstream>
#include <string>

namespace fourpop {

inline std::string number_text(double value, int digits) {
  std::ostringstream out;
  out.precision(digits);
  out << value;
  return out.str();
}

}  // namespace fourpop
