#include "fourpop/sph/particle_terms.hpp"

#include <algorithm>
#include <cmath>

#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/sph/artificial_stress.hpp"

namespace fourpop {

double viscosity_signal_speed(double density, double critical_compression, double bulk_modulus,
                              double longitudinal_speed, const SphOptions& options,
                              const MaterialParameters& material) {
  switch (options.viscosity_signal_speed) {
    case ViscositySignalSpeed::longitudinal:
      return longitudinal_speed;
    case ViscositySignalSpeed::bulk:
      return std::sqrt(bulk_modulus / density);
    case ViscositySignalSpeed::plastic:
      break;
  }
  const double bulk = std::sqrt(bulk_modulus / density);
  const double phi = density / material.matrix_density_kgpm3;
  // On Σ the accepted state sits at its own φc+ (the branch was reset through it), as in
  // courant_signal_speed.
  if (!(phi >= critical_compression * (1 - 1e-9))) return bulk;
  const double plastic =
      std::sqrt(compressive_strength_slope(phi, material) / material.matrix_density_kgpm3);
  return std::min(plastic, bulk);
}

SymmetricTensor3 particle_artificial_stress(const SymmetricTensor3& stress, double pressure,
                                            double density, const SphOptions& options,
                                            const MaterialParameters& material) {
  if (!(options.tensile_correction && options.tensile_epsilon > 0)) return {};
  if (options.tensile_scope == TensileCorrectionScope::elastic &&
      at_tensile_yield(pressure, density / material.matrix_density_kgpm3, material))
    return {};
  return artificial_stress(stress, density, options.tensile_epsilon);
}

}  // namespace fourpop
