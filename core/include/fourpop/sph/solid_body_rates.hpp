#pragma once
// The right-hand sides of solid-body SPH (docs/model.md §4): continuity, velocity gradient, Hooke +
// Jaumann stress rate, momentum with artificial viscosity and optional artificial stress. This
// header holds their options, rates and workspace, and the per-particle stress terms; the
// integrator's fused pair pass is in fourpop/sph/pair_rates.hpp, the readable full-list
// reference loops in fourpop/sph/continuity_velocity_gradient.hpp and
// fourpop/sph/momentum_equation.hpp.
// Physics modules read const state and write derivatives (docs/design.md §7).
#include <cstdint>
#include <span>
#include <vector>

#include "fourpop/material/material_parameters.hpp"
#include "fourpop/neighbour/neighbour_list.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/artificial_stress.hpp"
#include "fourpop/sph/deviatoric_stress.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

struct SphOptions {
  KernelType kernel = KernelType::cubic_spline;
  double viscosity_alpha = 1.0;
  double viscosity_beta = 2.0;
  bool balsara_switch = false;
  ViscositySignalSpeed viscosity_signal_speed = ViscositySignalSpeed::longitudinal;
  bool tensile_correction = true;
  double tensile_epsilon = 0.25;
  double tensile_exponent = 4.0;
  TensileCorrectionScope tensile_scope = TensileCorrectionScope::elastic;
  static SphOptions from(const Numerics& numerics);
};

// Time derivatives, one array per quantity.
struct SphRates {
  std::vector<double> ax, ay, az;                                        // dv/dt, m/s²
  std::vector<double> density_rate;                                      // dρ/dt, kg/m³/s
  std::vector<double> sxx_rate, syy_rate, sxy_rate, sxz_rate, syz_rate;  // dS/dt, Pa/s
  std::vector<double> max_viscous_mu;   // max over approaching neighbours of |μ_ij|, m/s
  std::vector<double> sound_speed;      // c_l = sqrt((K + 4μ/3)/ρ), m/s
  std::vector<double> viscosity_speed;  // the viscosity's signal speed c̄ (SphOptions), m/s
  // Power m_i v_i·a_i of each part of the momentum equation, W: summed over the particles, the
  // rate of change of kinetic energy due to the stress (σ/ρ²), artificial-stress and viscous terms.
  std::vector<double> stress_power, tensile_power, viscous_power;
  void resize(std::size_t n);
  // Same meaning as ParticleSet::permute.
  void permute(const std::vector<std::uint32_t>& order);
};

// What a pair loop reads of particle j, gathered into one record of three cache lines (instead
// of ~25 arrays): position, h, velocity, m, m/ρ, ρ, the viscosity's c̄, Δp, σ/ρ² and R.
struct alignas(64) PairInput {
  double x, y, z, h, vx, vy, vz, mass, volume, rho, c, spacing;
  SymmetricTensor3 s, r;
};
static_assert(sizeof(PairInput) == 192);

// What a pair loop accumulates per particle: ∇v (g.t[a][b] = ∂v_a/∂x_b), the stress,
// artificial-stress and viscous parts of dv/dt, and max |μ|.
struct alignas(32) PairSums {
  Tensor3 g;
  double as[3] = {0, 0, 0}, at[3] = {0, 0, 0}, av[3] = {0, 0, 0};
  double mu = 0;
};

// Intermediates of one evaluation, kept between calls to avoid reallocation.
struct SphWorkspace {
  // solid_body_rates: the gathered records, f_i, the row sums, the shear modulus at the current
  // φ and ∇v per particle.
  std::vector<PairInput> gathered;
  std::vector<double> balsara;  // f_i (only with the switch on)
  std::vector<PairSums> sums;
  std::vector<double> shear_modulus;
  // Per particle, both paths: ∂v_a/∂x_b.
  std::vector<Tensor3> velocity_gradient;
  // Per neighbour-list entry: (dW/dr)/r at r_ij, h̄_ij, and the artificial-stress weight f_ij^n.
  std::vector<double> gradient_factor, tensile_weight;
  // Per particle: current spacing (m/ρ)^(1/3), the artificial stress's reference Δp.
  std::vector<double> spacing;
  // Per particle (full-list reference path): σ/ρ² and the artificial stress R.
  std::vector<SymmetricTensor3> stress_over_rho2, artificial_stress;
  // Per particle: the Balsara factor f_i (only with the switch on).
  std::vector<double> viscosity_factor;
};

// R of a particle with stress σ, pressure p and filling factor φ as the options ask for it
// (docs/model.md §4): zero with the correction off, and with scope `elastic` where the particle
// fails in tension (p on T(φ)); else artificial_stress. Both rate paths take R from here.
SymmetricTensor3 particle_artificial_stress(const SymmetricTensor3& stress, double pressure,
                                            double density, const SphOptions& options,
                                            const MaterialParameters& material);

// The signal speed of the artificial viscosity for a particle of density ρ on the branch with
// φc+ = `critical_compression`, from its K(φ) and c_l (docs/model.md §4; ViscositySignalSpeed).
// The plastic speed sqrt(dΣ/dρ) is bounded by the bulk speed: on Σ below φ_t, dΣ/dφ is at most
// the branch's K(φ0′)/φ0′ (docs/model.md §3, the dense end). Both rate paths take c̄ from here.
double viscosity_signal_speed(double density, double critical_compression, double bulk_modulus,
                              double longitudinal_speed, const SphOptions& options,
                              const MaterialParameters& material);

// Per particle: sound speed, dS/dt (Hooke + Jaumann), σ/ρ² and artificial stress.
void stress_rates_and_stress_terms(const ParticleSet& particles, const MaterialParameters& material,
                                   const SphOptions& options,
                                   std::span<const std::uint8_t> prescribed, int threads,
                                   SphWorkspace& work, SphRates& rates);

}  // namespace fourpop
