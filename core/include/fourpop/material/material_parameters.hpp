#pragma once
// Parameters of the calibrated SiO2 porosity model (docs/model.md §3; Geretshauser et al. 2010,
// Table 1 of the four-population paper). Every parameter is declared once with unit and range in
// material_parameters.cpp; presets, overrides, validation and provenance all read that table.
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "fourpop/parameter.hpp"

namespace fourpop {

struct MaterialParameters {
  double bulk_modulus_rbd_pa = 4500.0;          // K0, bulk modulus at φ_RBD, Pa
  double bulk_modulus_exponent = 4.0;           // γ in K = K0 (φ/φ_RBD)^γ, 1
  double matrix_density_kgpm3 = 2000.0;         // ρ_s, density of the SiO2 matrix, kg/m³
  double filling_factor_rbd = 0.15;             // φ_RBD, 1
  double compressive_mean_pressure_pa = 260.0;  // p_m of Σ(φ), Pa
  double filling_factor_max = 0.58;             // φ_max of Σ(φ), 1
  double filling_factor_min = 0.12;             // φ_min of Σ(φ), 1
  double compressive_power = 0.58;              // Δ of Σ(φ) (exponent Δ·ln 10), 1
  double compressive_extension_width = 0.005;   // ε: Σ is constant for φ <= φ_min + ε, 1
  double tensile_strength_offset = 2.8;         // a in T = −10^(a + b φ) Pa, 1
  double tensile_strength_slope = 1.48;         // b in T = −10^(a + b φ) Pa, 1
  double shear_to_bulk_ratio = 0.5;             // μ/K, 1
};

// The declaration of one material parameter: its range and where it lives in the struct.
struct MaterialParameterDeclaration {
  ParameterDeclaration range;
  double MaterialParameters::*member;
};

// All material parameters, in a fixed order (the order of provenance records).
std::span<const MaterialParameterDeclaration> material_parameter_declarations();

inline constexpr std::string_view kDefaultMaterialPreset = "sio2-geretshauser2010";

// The preset's parameters; throws SpecError("material.preset") for an unknown name.
MaterialParameters material_preset(std::string_view name);

// Applies overrides by parameter name; throws SpecError("material.overrides.NAME") for an unknown
// name or a value out of range.
void apply_material_overrides(MaterialParameters& parameters,
                              const std::map<std::string, double>& overrides);

// Checks every parameter against its declaration and the cross-constraints of the model
// (φ_min + ε < φ_max); throws SpecError naming the field.
void validate_material(const MaterialParameters& parameters);

// Parameter name -> value, for provenance.
std::map<std::string, double> material_to_map(const MaterialParameters& parameters);

}  // namespace fourpop
