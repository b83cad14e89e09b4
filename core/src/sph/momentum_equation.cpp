#include <cmath>

#include "fourpop/sph/artificial_viscosity.hpp"
#include "fourpop/sph/solid_body_rates.hpp"

namespace fourpop {

void momentum_equation(const ParticleSet& p, const NeighbourList& list, const SphOptions& options,
                       std::span<const std::uint8_t> prescribed, int threads,
                       const SphWorkspace& w, SphRates& rates) {
  const std::size_t n = p.size();
  const bool tensile = options.tensile_correction && options.tensile_epsilon > 0;
  const double alpha = options.viscosity_alpha, beta = options.viscosity_beta;
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* z = p.z.data();
  const double* vx = p.vx.data();
  const double* vy = p.vy.data();
  const double* vz = p.vz.data();
  const double* m = p.mass.data();
  const double* rho = p.density.data();
  const double* h = p.smoothing_length.data();
  const double* c = rates.sound_speed.data();
  const double* gf = w.gradient_factor.data();
  const double* tw = w.tensile_weight.data();
  const double *axx = w.axx.data(), *ayy = w.ayy.data(), *azz = w.azz.data();
  const double *axy = w.axy.data(), *axz = w.axz.data(), *ayz = w.ayz.data();
  const double *rxx = w.rxx.data(), *ryy = w.ryy.data(), *rzz = w.rzz.data();
  const double *rxy = w.rxy.data(), *rxz = w.rxz.data(), *ryz = w.ryz.data();
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    if (!prescribed.empty() && prescribed[i]) {
      rates.ax[i] = rates.ay[i] = rates.az[i] = 0;
      rates.max_viscous_mu[i] = 0;
      continue;
    }
    const double xi = x[i], yi = y[i], zi = z[i];
    const double vxi = vx[i], vyi = vy[i], vzi = vz[i];
    const double hi = h[i], ci = c[i], rhoi = rho[i];
    const double axxi = axx[i], ayyi = ayy[i], azzi = azz[i];
    const double axyi = axy[i], axzi = axz[i], ayzi = ayz[i];
    // The artificial-stress arrays exist only when the correction is on.
    const double rxxi = tensile ? rxx[i] : 0, ryyi = tensile ? ryy[i] : 0;
    const double rzzi = tensile ? rzz[i] : 0, rxyi = tensile ? rxy[i] : 0;
    const double rxzi = tensile ? rxz[i] : 0, ryzi = tensile ? ryz[i] : 0;
    double ax = 0, ay = 0, az = 0, max_mu = 0;
    const std::uint64_t begin = list.offsets[i], end = list.offsets[i + 1];
    for (std::uint64_t k = begin; k < end; ++k) {
      const std::uint32_t j = list.neighbours[k];
      const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
      const double dvx = vxi - vx[j], dvy = vyi - vy[j], dvz = vzi - vz[j];
      const double r2 = dx * dx + dy * dy + dz * dz;
      double mu;
      // Every pair quantity below is formed symmetrically in i and j (sums, means, and
      // v_ij·r_ij), so the pair force is exactly antisymmetric.
      const double viscosity =
          monaghan_viscosity(dvx * dx + dvy * dy + dvz * dz, r2, 0.5 * (hi + h[j]),
                             0.5 * (ci + c[j]), 0.5 * (rhoi + rho[j]), alpha, beta, mu);
      max_mu = std::max(max_mu, -mu);
      double txx = axxi + axx[j], tyy = ayyi + ayy[j], tzz = azzi + azz[j];
      double txy = axyi + axy[j], txz = axzi + axz[j], tyz = ayzi + ayz[j];
      if (tensile) {
        const double f = tw[k];
        txx += f * (rxxi + rxx[j]);
        tyy += f * (ryyi + ryy[j]);
        tzz += f * (rzzi + rzz[j]);
        txy += f * (rxyi + rxy[j]);
        txz += f * (rxzi + rxz[j]);
        tyz += f * (ryzi + ryz[j]);
      }
      txx -= viscosity;
      tyy -= viscosity;
      tzz -= viscosity;
      const double s = m[j] * gf[k];
      ax += s * (txx * dx + txy * dy + txz * dz);
      ay += s * (txy * dx + tyy * dy + tyz * dz);
      az += s * (txz * dx + tyz * dy + tzz * dz);
    }
    rates.ax[i] = ax;
    rates.ay[i] = ay;
    rates.az[i] = az;
    rates.max_viscous_mu[i] = max_mu;
  }
}

}  // namespace fourpop
