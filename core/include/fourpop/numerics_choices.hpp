#pragma once
// Every numerical choice of a run that the paper leaves open (docs/numerics.md), by name, for
// the outcome's provenance: the spec's numerics resolved plus the fixed choices of the code.
#include <map>
#include <string>

#include "fourpop/scenario/collision_spec.hpp"

namespace fourpop {

std::map<std::string, std::string> numerics_choices(const Numerics& numerics);

}  // namespace fourpop
