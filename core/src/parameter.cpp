#include "fourpop/parameter.hpp"

#include <cmath>
#include <sstream>

namespace fourpop {

std::string describe_range(const ParameterDeclaration& declaration) {
  std::ostringstream out;
  out.precision(6);
  out << (declaration.min_inclusive ? '[' : '(') << declaration.min << ", " << declaration.max
      << (declaration.max_inclusive ? ']' : ')');
  if (declaration.unit != "1") out << ' ' << declaration.unit;
  return out.str();
}

bool in_range(const ParameterDeclaration& declaration, double value) {
  if (std::isnan(value)) return false;
  const bool above_min =
      declaration.min_inclusive ? value >= declaration.min : value > declaration.min;
  const bool below_max =
      declaration.max_inclusive ? value <= declaration.max : value < declaration.max;
  return above_min && below_max;
}

void check_parameter(const ParameterDeclaration& declaration, double value) {
  if (in_range(declaration, value)) return;
  std::ostringstream message;
  message.precision(6);
  message << "value " << value << " is outside the allowed range " << describe_range(declaration);
  throw SpecError(std::string(declaration.name), message.str());
}

}  // namespace fourpop
