#include "fourpop/sph/solid_body_rates.hpp"

#include <algorithm>
#include <cmath>

#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/sph/artificial_stress.hpp"
#include "fourpop/sph/balsara_switch.hpp"
#include "fourpop/sph/deviatoric_stress.hpp"

namespace fourpop {

SphOptions SphOptions::from(const Numerics& n) {
  SphOptions o;
  o.kernel = n.kernel;
  o.viscosity_alpha = n.viscosity_alpha;
  o.viscosity_beta = n.viscosity_beta;
  o.balsara_switch = n.viscosity_switch == ViscositySwitch::balsara;
  o.viscosity_signal_speed = n.viscosity_signal_speed;
  o.tensile_correction = n.tensile_correction;
  o.tensile_epsilon = n.tensile_epsilon;
  o.tensile_exponent = n.tensile_exponent;
  o.tensile_scope = n.tensile_correction_scope;
  return o;
}

namespace {
template <class F>
void for_each_rate_array(SphRates& r, F&& f) {
  for (auto* v : {&r.ax, &r.ay, &r.az, &r.density_rate, &r.sxx_rate, &r.syy_rate, &r.sxy_rate,
                  &r.sxz_rate, &r.syz_rate, &r.max_viscous_mu, &r.sound_speed, &r.viscosity_speed,
                  &r.stress_power, &r.tensile_power, &r.viscous_power})
    f(*v);
}
}  // namespace

void SphRates::resize(std::size_t n) {
  for_each_rate_array(*this, [n](std::vector<double>& v) { v.resize(n, 0.0); });
}

void SphRates::permute(const std::vector<std::uint32_t>& order) {
  for_each_rate_array(*this, [&order](std::vector<double>& v) {
    std::vector<double> sorted(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = v[order[k]];
    v.swap(sorted);
  });
}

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

void stress_rates_and_stress_terms(const ParticleSet& p, const MaterialParameters& material,
                                   const SphOptions& options,
                                   std::span<const std::uint8_t> prescribed, int threads,
                                   SphWorkspace& w, SphRates& rates) {
  const std::size_t n = p.size();
  w.stress_over_rho2.resize(n);
  if (options.tensile_correction) w.artificial_stress.assign(n, SymmetricTensor3{});
  if (w.velocity_gradient.size() != n) w.velocity_gradient.assign(n, Tensor3{});
  rates.resize(n);
  if (options.balsara_switch) w.viscosity_factor.resize(n);
  const bool tensile = options.tensile_correction && options.tensile_epsilon > 0;
  const double matrix_density = material.matrix_density_kgpm3;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    const double rho = p.density[i];
    const double phi = rho / matrix_density;  // docs/model.md §2, φ = ρ/ρ_s
    // The moduli at the particle's current φ (docs/model.md §4, "the particle's current modulus").
    const double bulk = bulk_modulus(phi, material);
    const double shear = shear_modulus(phi, material);
    rates.sound_speed[i] = std::sqrt((bulk + 4.0 * shear / 3.0) / rho);  // c_l
    rates.viscosity_speed[i] = viscosity_signal_speed(rho, p.critical_compression[i], bulk,
                                                      rates.sound_speed[i], options, material);
    if (options.balsara_switch) {
      // ∇·v = tr g, |∇×v| from the antisymmetric part of g[a][b] = ∂v_a/∂x_b.
      const auto& g = w.velocity_gradient[i].t;
      const double curl_x = g[2][1] - g[1][2], curl_y = g[0][2] - g[2][0];
      const double curl_z = g[1][0] - g[0][1];
      w.viscosity_factor[i] =
          balsara_factor(w.velocity_gradient[i].trace(),
                         std::sqrt(curl_x * curl_x + curl_y * curl_y + curl_z * curl_z),
                         rates.sound_speed[i], p.smoothing_length[i]);
    }
    const SymmetricTensor3 s = p.deviator(i);
    if (prescribed.empty() || !prescribed[i]) {
      const SymmetricTensor3 ds = jaumann_stress_rate(w.velocity_gradient[i], s, shear);
      rates.sxx_rate[i] = ds.xx;
      rates.syy_rate[i] = ds.yy;
      rates.sxy_rate[i] = ds.xy;
      rates.sxz_rate[i] = ds.xz;
      rates.syz_rate[i] = ds.yz;
    }
    // σ = −p I + S (docs/model.md §2), divided by ρ² for the momentum equation.
    const SymmetricTensor3 sigma = SymmetricTensor3::stress(p.pressure[i], s);
    w.stress_over_rho2[i] = sigma * (1.0 / (rho * rho));
    if (tensile)
      w.artificial_stress[i] =
          particle_artificial_stress(sigma, p.pressure[i], rho, options, material);
  }
}

}  // namespace fourpop
