#pragma once
// The per-particle history type of the run's material model (docs/design.md §7, "The material
// seam"): the half of the registration the particle set needs, kept apart from
// fourpop/material/registered_material_model.hpp because the model's functions take the particle
// set (which holds this history). That header checks that the two halves name the same model.
#include "fourpop/material/material_history.hpp"
#include "fourpop/material/sirono_porosity_history.hpp"

namespace fourpop {

using RunMaterialHistory = SironoPorosityHistory;
static_assert(MaterialHistory<RunMaterialHistory>);

}  // namespace fourpop
