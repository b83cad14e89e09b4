#include "fourpop/sph/porosity_stress_update.hpp"

#include <cmath>

#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/sph/deviatoric_stress.hpp"

namespace fourpop {

void update_pressure_and_yield(ParticleSet& p, const MaterialUpdate& model,
                               std::span<const std::uint8_t> prescribed, bool commit_history,
                               int threads) {
  const std::size_t n = p.size();
  const MaterialParameters& material = model.parameters;
  const double matrix_density = material.matrix_density_kgpm3;
  const bool radial_return = model.von_mises_rule == VonMisesRule::radial_return;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    if (!prescribed.empty() && prescribed[i]) continue;
    const double rho = p.density[i];
    // A non-finite or non-positive density is reported by the integrator's state check with the
    // particle named; the EOS is not asked to make sense of it.
    if (!(rho > 0) || !std::isfinite(rho)) continue;
    const double phi = rho / matrix_density;
    const PorosityHistory history{p.reference_filling_factor[i], p.critical_compression[i],
                                  p.critical_tension[i]};
    const PorosityUpdate update = update_porosity(phi, history, material, model.compaction);
    p.pressure[i] = update.pressure;
    if (commit_history) {
      p.reference_filling_factor[i] = update.history.reference_filling_factor;
      p.critical_compression[i] = update.history.critical_compression;
      p.critical_tension[i] = update.history.critical_tension;
    }
    // MODEL.md §3, von Mises: S → f S, J2 = ½ S:S, radial return or squared factor.
    const Deviator s{p.sxx[i], p.syy[i], p.sxy[i], p.sxz[i], p.syz[i]};
    const double f =
        von_mises_factor(second_invariant(s), shear_strength(phi, material), radial_return);
    if (f < 1.0) {
      p.sxx[i] *= f;
      p.syy[i] *= f;
      p.sxy[i] *= f;
      p.sxz[i] *= f;
      p.syz[i] *= f;
    }
  }
}

}  // namespace fourpop
