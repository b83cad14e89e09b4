#include "fourpop/material/material_parameters.hpp"

#include <array>
#include <sstream>

namespace fourpop {
namespace {

using P = MaterialParameters;

// docs/model.md §3 table. Ranges are what keeps the model well defined (positive moduli and
// densities, filling factors in (0, 1)), not the calibrated values' uncertainty.
constexpr std::array<MaterialParameterDeclaration, 12> kDeclarations{{
    {{"bulk_modulus_rbd_pa", "Pa", 0.0, 1e12, false, true, "K0, bulk modulus at φ_RBD"},
     &P::bulk_modulus_rbd_pa},
    {{"bulk_modulus_exponent", "1", 0.0, 10.0, true, true, "γ of K = K0 (φ/φ_RBD)^γ"},
     &P::bulk_modulus_exponent},
    {{"matrix_density_kgpm3", "kg/m^3", 0.0, 2e4, false, true, "ρ_s, matrix density"},
     &P::matrix_density_kgpm3},
    {{"filling_factor_rbd", "1", 0.0, 1.0, false, false, "φ_RBD"}, &P::filling_factor_rbd},
    {{"compressive_mean_pressure_pa", "Pa", 0.0, 1e12, false, true, "p_m of Σ(φ)"},
     &P::compressive_mean_pressure_pa},
    {{"filling_factor_max", "1", 0.0, 1.0, false, false, "φ_max of Σ(φ)"}, &P::filling_factor_max},
    {{"filling_factor_min", "1", 0.0, 1.0, true, false, "φ_min of Σ(φ)"}, &P::filling_factor_min},
    {{"compressive_power", "1", 0.0, 10.0, false, true, "Δ of Σ(φ)"}, &P::compressive_power},
    {{"compressive_extension_width", "1", 0.0, 0.5, true, false, "ε of Σ(φ)"},
     &P::compressive_extension_width},
    {{"tensile_strength_offset", "1", -10.0, 20.0, true, true, "a of T = −10^(a + b φ) Pa"},
     &P::tensile_strength_offset},
    {{"tensile_strength_slope", "1", -50.0, 50.0, true, true, "b of T = −10^(a + b φ) Pa"},
     &P::tensile_strength_slope},
    {{"shear_to_bulk_ratio", "1", 0.0, 1.5, true, true, "μ/K"}, &P::shear_to_bulk_ratio},
}};

// The calibrated SiO2 dust of Geretshauser et al. (2010): the struct's defaults are that table.
constexpr std::array<std::string_view, 1> kPresetNames{kDefaultMaterialPreset};

}  // namespace

std::span<const MaterialParameterDeclaration> material_parameter_declarations() {
  return kDeclarations;
}

MaterialParameters material_preset(std::string_view name) {
  if (name.empty() || name == kDefaultMaterialPreset) return MaterialParameters{};
  std::ostringstream known;
  for (std::size_t i = 0; i < kPresetNames.size(); ++i) known << (i ? ", " : "") << kPresetNames[i];
  throw SpecError("material.preset",
                  "unknown preset '" + printable(name) + "' (allowed: " + known.str() + ")");
}

void apply_material_overrides(MaterialParameters& parameters,
                              const std::map<std::string, double>& overrides) {
  for (const auto& [name, value] : overrides) {
    const MaterialParameterDeclaration* found = nullptr;
    for (const auto& d : kDeclarations)
      if (d.range.name == name) found = &d;
    if (!found) {
      std::ostringstream known;
      for (std::size_t i = 0; i < kDeclarations.size(); ++i)
        known << (i ? ", " : "") << kDeclarations[i].range.name;
      throw SpecError("material.overrides." + printable(name),
                      "unknown material parameter (allowed: " + known.str() + ")");
    }
    ParameterDeclaration named = found->range;
    const std::string field = "material.overrides." + name;
    named.name = field;
    check_parameter(named, value);
    parameters.*(found->member) = value;
  }
}

void validate_material(const MaterialParameters& parameters) {
  for (const auto& d : kDeclarations) {
    ParameterDeclaration named = d.range;
    const std::string field = "material." + std::string(d.range.name);
    named.name = field;
    check_parameter(named, parameters.*(d.member));
  }
  if (!(parameters.filling_factor_min + parameters.compressive_extension_width <
        parameters.filling_factor_max)) {
    throw SpecError("material.filling_factor_max",
                    "must exceed filling_factor_min + compressive_extension_width, or Σ(φ) has "
                    "no compressive branch");
  }
}

std::map<std::string, double> material_to_map(const MaterialParameters& parameters) {
  std::map<std::string, double> values;
  for (const auto& d : kDeclarations) values[std::string(d.range.name)] = parameters.*(d.member);
  return values;
}

}  // namespace fourpop
