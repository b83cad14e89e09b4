#pragma once
// The material model the core runs (docs/design.md §7, "The material seam"): the one
// registration, with its history half in fourpop/material/registered_material_history.hpp (which
// the particle set includes). Every core caller of the material law goes through RunMaterialModel.
#include <concepts>

#include "fourpop/material/material_model.hpp"
#include "fourpop/material/registered_material_history.hpp"
#include "fourpop/material/sirono_porosity_model.hpp"

namespace fourpop {

using RunMaterialModel = SironoPorosityModel;
static_assert(MaterialModel<RunMaterialModel>);
static_assert(std::same_as<RunMaterialModel::History, RunMaterialHistory>,
              "registered_material_history.hpp must name the history of RunMaterialModel");

}  // namespace fourpop
