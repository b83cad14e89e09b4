#include "fourpop/sph/momentum_equation.hpp"

#include <cmath>

#include "fourpop/sph/artificial_stress.hpp"
#include "fourpop/sph/balsara_switch.hpp"
#include "fourpop/sph/pair_terms.hpp"

namespace fourpop {

void momentum_equation(const ParticleSet& p, const NeighbourList& list, const SphOptions& options,
                       std::span<const std::uint8_t> prescribed, int threads, const SphWorkspace& w,
                       SphRates& rates) {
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
  const double* c = rates.viscosity_speed.data();  // c̄ of the viscosity
  const double* gf = w.gradient_factor.data();
  const double* tw = w.tensile_weight.data();
  const bool balsara = options.balsara_switch;
  const double* vf = w.viscosity_factor.data();
  const SymmetricTensor3* a = w.stress_over_rho2.data();  // σ/ρ²
  const SymmetricTensor3* R = w.artificial_stress.data();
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
    const SymmetricTensor3 ai = a[i];
    // The artificial-stress array exists only when the correction is on.
    const SymmetricTensor3 ri = tensile ? R[i] : SymmetricTensor3{};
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
      const SymmetricTensor3& aj = a[j];
      const double txx = ai.xx + aj.xx, tyy = ai.yy + aj.yy, tzz = ai.zz + aj.zz;
      const double txy = ai.xy + aj.xy, txz = ai.xz + aj.xz, tyz = ai.yz + aj.yz;
      const double s = m[j] * gf[k];
      if (tensile) {
        const double f = tw[k];
        const SymmetricTensor3& rj = R[j];
        const double qxx = f * (ri.xx + rj.xx), qyy = f * (ri.yy + rj.yy);
        const double qzz = f * (ri.zz + rj.zz), qxy = f * (ri.xy + rj.xy);
        const double qxz = f * (ri.xz + rj.xz), qyz = f * (ri.yz + rj.yz);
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
    rates.stress_power[i] =
        mi * (vxi * ax + vyi * ay + vzi * az) - rates.viscous_power[i] - rates.tensile_power[i];
  }
}

}  // namespace fourpop
