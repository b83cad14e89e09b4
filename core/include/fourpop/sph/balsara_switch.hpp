#pragma once
// The Balsara (1995) switch of the artificial viscosity, docs/model.md §4
// (numerics.viscosity_switch = balsara). The viscosity itself, Monaghan's Π_ij, is a pair term:
// fourpop/sph/pair_terms.hpp.
namespace fourpop {

// Balsara (1995) switch: f_i = |∇·v| / (|∇·v| + |∇×v| + 10⁻⁴ c_i/h_i) ∈ [0, 1], close to 1 in
// compression and close to 0 in shear-dominated flow; the pair viscosity is scaled by the mean
// (f_i + f_j)/2, which keeps Π_ij symmetric.
inline double balsara_factor(double divergence, double curl_norm, double sound_speed,
                             double smoothing_length) noexcept {
  const double d = divergence < 0 ? -divergence : divergence;
  return d / (d + curl_norm + 1e-4 * sound_speed / smoothing_length);
}

}  // namespace fourpop
