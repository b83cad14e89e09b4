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
  const bool balsara = options.balsara_switch;
  const double* vf = w.viscosity_factor.data();
  const double *axx = w.axx.data(), *ayy = w.ayy.data(), *azz = w.azz.data();
  const double *axy = w.axy.data(), *axz = w.axz.data(), *ayz = w.ayz.data();
  const double *rxx = w.rxx.data(), *ryy = w.ryy.data(), *rzz = w.rzz.data();
  const double *rxy = w.rxy.data(), *rxz = w.rxz.data(), *ryz = w.ryz.data();
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    if (!prescribed.empty() && prescribed[i]) {
      rates.ax[i] = rates.ay[i] = rates.az[i] = 0;
      rates.max_viscous_mu[i] = 0;
      rates.viscous_power[i] = rates.tensile_power[i] = rates.stress_power[i] = 0;
      continue;
    }
    const double xi = x[i], yi = y[i], zi = z[i];
    const double vxi = vx[i], vyi = vy[i], vzi = vz[i];
    const double hi = h[i], ci = c[i], rhoi = rho[i];
    const double fi = balsara ? vf[i] : 1.0;
    const double axxi = axx[i], ayyi = ayy[i], azzi = azz[i];
    const double axyi = axy[i], axzi = axz[i], ayzi = ayz[i];
    // The artificial-stress arrays exist only when the correction is on.
    const double rxxi = tensile ? rxx[i] : 0, ryyi = tensile ? ryy[i] : 0;
    const double rzzi = tensile ? rzz[i] : 0, rxyi = tensile ? rxy[i] : 0;
    const double rxzi = tensile ? rxz[i] : 0, ryzi = tensile ? ryz[i] : 0;
    double ax = 0, ay = 0, az = 0, max_mu = 0;
    // The viscous and artificial-stress parts of a_i, for their power m_i v_i·a_i (docs/physics.md,
    // energy channels); summed over i they equal the pair-symmetric ½ Σ_ij m_i m_j v_ij·(…)∇W.
    double vx_visc = 0, vy_visc = 0, vz_visc = 0, vx_tens = 0, vy_tens = 0, vz_tens = 0;
    const std::uint64_t begin = list.offsets[i], end = list.offsets[i + 1];
    for (std::uint64_t k = begin; k < end; ++k) {
      const std::uint32_t j = list.neighbours[k];
      const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
      const double dvx = vxi - vx[j], dvy = vyi - vy[j], dvz = vzi - vz[j];
      const double r2 = dx * dx + dy * dy + dz * dz;
      double mu;
      // Every pair quantity below is formed symmetrically in i and j (sums, means, and
      // v_ij·r_ij), so the pair force is exactly antisymmetric.
      double viscosity =
          monaghan_viscosity(dvx * dx + dvy * dy + dvz * dz, r2, 0.5 * (hi + h[j]),
                             0.5 * (ci + c[j]), 0.5 * (rhoi + rho[j]), alpha, beta, mu);
      if (balsara) viscosity *= 0.5 * (fi + vf[j]);
      max_mu = std::max(max_mu, -mu);
      const double txx = axxi + axx[j], tyy = ayyi + ayy[j], tzz = azzi + azz[j];
      const double txy = axyi + axy[j], txz = axzi + axz[j], tyz = ayzi + ayz[j];
      const double s = m[j] * gf[k];
      if (tensile) {
        const double f = tw[k];
        const double qxx = f * (rxxi + rxx[j]), qyy = f * (ryyi + ryy[j]);
        const double qzz = f * (rzzi + rzz[j]), qxy = f * (rxyi + rxy[j]);
        const double qxz = f * (rxzi + rxz[j]), qyz = f * (ryzi + ryz[j]);
        vx_tens += s * (qxx * dx + qxy * dy + qxz * dz);
        vy_tens += s * (qxy * dx + qyy * dy + qyz * dz);
        vz_tens += s * (qxz * dx + qyz * dy + qzz * dz);
      }
      vx_visc -= s * viscosity * dx;
      vy_visc -= s * viscosity * dy;
      vz_visc -= s * viscosity * dz;
      ax += s * (txx * dx + txy * dy + txz * dz);
      ay += s * (txy * dx + tyy * dy + tyz * dz);
      az += s * (txz * dx + tyz * dy + tzz * dz);
    }
    ax += vx_tens + vx_visc;
    ay += vy_tens + vy_visc;
    az += vz_tens + vz_visc;
    rates.ax[i] = ax;
    rates.ay[i] = ay;
    rates.az[i] = az;
    rates.max_viscous_mu[i] = max_mu;
    const double mi = m[i];
    rates.viscous_power[i] = mi * (vxi * vx_visc + vyi * vy_visc + vzi * vz_visc);
    rates.tensile_power[i] = mi * (vxi * vx_tens + vyi * vy_tens + vzi * vz_tens);
    rates.stress_power[i] = mi * (vxi * ax + vyi * ay + vzi * az) - rates.viscous_power[i] -
                            rates.tensile_power[i];
  }
}

}  // namespace fourpop
