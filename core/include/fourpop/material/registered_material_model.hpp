#pragma once
// The material model the core runs (docs/design.md §7, "The material seam"): the one
// registration. Every core caller of the material law goes through RunMaterialModel.
#include "fourpop/material/material_model.hpp"
#include "fourpop/material/sirono_porosity_model.hpp"

namespace fourpop {

using RunMaterialModel = SironoPorosityModel;
static_assert(MaterialModel<RunMaterialModel>);

}  // namespace fourpop
