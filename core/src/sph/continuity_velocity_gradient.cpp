#include "fourpop/sph/continuity_velocity_gradient.hpp"

#include <cmath>

#include "fourpop/kernel/smoothing_kernel.hpp"
#include "fourpop/sph/artificial_stress.hpp"
#include "fourpop/sph/pair_terms.hpp"

namespace fourpop {
namespace {

template <class K>
void loop(const ParticleSet& p, const NeighbourList& list, const SphOptions& options,
          std::span<const std::uint8_t> prescribed, int threads, SphWorkspace& w, SphRates& rates) {
  const std::size_t n = p.size();
  const bool tensile = options.tensile_correction && options.tensile_epsilon > 0;
  const double exponent = options.tensile_exponent;
  const bool exponent_four = exponent == 4.0;
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* z = p.z.data();
  const double* vx = p.vx.data();
  const double* vy = p.vy.data();
  const double* vz = p.vz.data();
  const double* m = p.mass.data();
  const double* rho = p.density.data();
  const double* h = p.smoothing_length.data();
  double* gf = w.gradient_factor.data();
  double* tw = w.tensile_weight.data();
  // docs/model.md §4: the artificial stress compares W(r) with W(Δp) at the particles' current
  // spacing Δp = (m/ρ)^(1/3), not the initial Δx: with h fixed, compacted pairs sit closer than
  // Δx, and a weight scaled to Δx grows several-fold and pushes compacted dust apart.
  double* spacing = w.spacing.data();
  if (tensile) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t i = 0; i < n; ++i) spacing[i] = std::cbrt(m[i] / rho[i]);
  }
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    if (!prescribed.empty() && prescribed[i]) continue;
    const double xi = x[i], yi = y[i], zi = z[i];
    const double vxi = vx[i], vyi = vy[i], vzi = vz[i], hi = h[i];
    double g[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    const std::uint64_t begin = list.offsets[i], end = list.offsets[i + 1];
    for (std::uint64_t k = begin; k < end; ++k) {
      const std::uint32_t j = list.neighbours[k];
      const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double hij = 0.5 * (hi + h[j]);
      const double inv_h = 1.0 / hij;
      const double q = r * inv_h;
      const double inv_h2 = inv_h * inv_h;
      const double factor = K::norm * inv_h2 * inv_h2 * inv_h * K::shape_slope_over_q(q);
      gf[k] = factor;
      if (tensile) {
        // f_ij = W(r)/W(Δp_ij) = w(q)/w(Δp_ij/h̄), Δp_ij the pair-mean current spacing.
        const double ratio =
            K::shape(q) /
            K::shape(artificial_stress_reference_q(0.5 * (spacing[i] + spacing[j]) * inv_h));
        const double r2 = ratio * ratio;
        tw[k] = exponent_four ? r2 * r2 : std::pow(ratio, exponent);
      }
      // docs/model.md §4, (∂v_a/∂x_b)_i = Σ_j (m_j/ρ_j)(v_j − v_i)_a ∂_b W_ij.
      const double c = -(m[j] / rho[j]) * factor;  // (v_i − v_j) carries the sign
      const double dvx = vxi - vx[j], dvy = vyi - vy[j], dvz = vzi - vz[j];
      g[0] += c * dvx * dx;
      g[1] += c * dvx * dy;
      g[2] += c * dvx * dz;
      g[3] += c * dvy * dx;
      g[4] += c * dvy * dy;
      g[5] += c * dvy * dz;
      g[6] += c * dvz * dx;
      g[7] += c * dvz * dy;
      g[8] += c * dvz * dz;
    }
    Tensor3& out = w.velocity_gradient[i];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) out.t[a][b] = g[3 * a + b];
    // docs/model.md §4, continuity: dρ_i/dt = ρ_i Σ_j (m_j/ρ_j)(v_i − v_j)·∇_i W_ij = −ρ_i
    // tr(∇v)_i.
    rates.density_rate[i] = -rho[i] * (g[0] + g[4] + g[8]);
  }
}

}  // namespace

void continuity_and_velocity_gradient(const ParticleSet& particles, const NeighbourList& list,
                                      const SphOptions& options,
                                      std::span<const std::uint8_t> prescribed, int threads,
                                      SphWorkspace& work, SphRates& rates) {
  const std::size_t n = particles.size();
  const std::size_t pairs = list.interactions();
  work.gradient_factor.resize(pairs);
  if (options.tensile_correction) {
    work.tensile_weight.resize(pairs);
    work.spacing.resize(n);
  }
  work.velocity_gradient.assign(n, Tensor3{});
  rates.resize(n);
  with_kernel(options.kernel, [&](auto kernel) {
    loop<decltype(kernel)>(particles, list, options, prescribed, threads, work, rates);
  });
}

}  // namespace fourpop
