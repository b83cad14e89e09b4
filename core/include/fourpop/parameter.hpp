#pragma once
// Every input parameter is declared once, with its unit and valid range; validation reads the
// declaration so the message a user sees always names the field and the allowed range.
#include <limits>
#include <string>
#include <string_view>

#include "fourpop/error.hpp"

namespace fourpop {

struct ParameterDeclaration {
  std::string_view name;  // spec path or parameter name, e.g. "target.radius_m"
  std::string_view unit;  // SI unit, "1" for dimensionless
  double min;             // lower bound
  double max;             // upper bound
  bool min_inclusive = true;
  bool max_inclusive = true;
  std::string_view meaning = {};
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// "(0, 0.58) 1" style description of the allowed range.
std::string describe_range(const ParameterDeclaration& declaration);

// True when value lies in the declared range (NaN never does).
bool in_range(const ParameterDeclaration& declaration, double value);

// Throws SpecError naming the field and the allowed range when value is out of range.
void check_parameter(const ParameterDeclaration& declaration, double value);

}  // namespace fourpop
