#pragma once
// The integrator's pass for the SPH right-hand sides (docs/model.md §4; docs/numerics.md, "One
// pair pass"): all of SphRates from the state in one fused SIMD pass over the pairs, each pair
// term from fourpop/sph/pair_terms.hpp. Its records, sums and workspace are declared here; the
// options and rates in fourpop/sph/sph_rates.hpp.
#include <cstdint>
#include <span>
#include <vector>

#include "fourpop/material/material_parameters.hpp"
#include "fourpop/neighbour/neighbour_list.hpp"
#include "fourpop/sph/particles.hpp"
#include "fourpop/sph/sph_rates.hpp"
#include "fourpop/sph/tensor.hpp"

namespace fourpop {

// What a pair loop reads of particle j, gathered into one record of three cache lines (instead
// of ~25 arrays): position, h, velocity, m, m/ρ, ρ, the viscosity's c̄, Δp, σ/ρ² and R.
struct alignas(64) PairInput {
  double x, y, z, h, vx, vy, vz, mass, volume, rho, c, spacing;
  SymmetricTensor3 s, r;
};
static_assert(sizeof(PairInput) == 192);

// The record with the kernel-gradient correction on: PairInput, then M = σ/ρ² L for the
// corrected momentum term (corrected_momentum_stress_term in fourpop/sph/pair_terms.hpp), padded
// to whole cache lines (the pass transposes only the first 36 doubles, up to M and three of the
// padding). The pass without the correction keeps the smaller record.
struct alignas(64) CorrectedPairInput {
  PairInput base;
  Tensor3 m;
  double padding[7] = {0, 0, 0, 0, 0, 0, 0};
};
static_assert(sizeof(CorrectedPairInput) == 320);

// What a pair loop accumulates per particle: ∇v (g.t[a][b] = ∂v_a/∂x_b), the stress,
// artificial-stress and viscous parts of dv/dt, and max |μ|.
struct alignas(32) PairSums {
  Tensor3 g;
  double as[3] = {0, 0, 0}, at[3] = {0, 0, 0}, av[3] = {0, 0, 0};
  double mu = 0;
};

// The intermediates of solid_body_rates, kept between calls to avoid reallocation: the gathered
// records (n particles, then a sentinel), the Balsara factors f_i (only with the switch on), the
// row sums, the shear modulus at the current φ, and the kernel-gradient corrections L_i with the
// corrected records (only with numerics.kernel_gradient_correction on, and then instead of
// `gathered`).
struct SphWorkspace {
  std::vector<PairInput> gathered;
  std::vector<CorrectedPairInput> corrected;
  std::vector<double> balsara;
  std::vector<PairSums> sums;
  std::vector<double> shear_modulus;
  std::vector<SymmetricTensor3> correction;
};

// The integrator's path: all of SphRates from the state, on a FULL list (row i holds every
// neighbour j) that may hold pairs beyond the support (a Verlet skin): they add nothing, by
// |r_ij| < support_factor · h̄_ij. The tests' brute-force reference
// (tests/support/reference_sph_rates.hpp) forms the same pair terms in list order; the pass sums
// them in SIMD lanes, so the two agree to round-off. Each row writes only its own sums: the
// result is the same for every thread count.
void solid_body_rates(const ParticleSet& particles, const MaterialParameters& material,
                      const NeighbourList& list, double support_factor, const SphOptions& options,
                      std::span<const std::uint8_t> prescribed, int threads, SphWorkspace& work,
                      SphRates& rates);

}  // namespace fourpop
