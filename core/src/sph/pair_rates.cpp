// The integrator's fast path for the SPH right-hand sides (docs/model.md §4; docs/numerics.md,
// "Throughput"): the same equations as continuity_velocity_gradient.cpp, solid_body_rates.cpp and
// momentum_equation.cpp, on a HALF Verlet list (each pair once, pairs the skin added beyond the
// support 2h̄ skipped), with the per-particle fields gathered into one record and, without the
// Balsara switch, continuity, ∇v and momentum in ONE pass over the pairs (σ/ρ², R, c and Δp
// depend on the state only, not on ∇v). Pair (i, j) adds its term to i and the mirrored term to
// j; each thread accumulates into its own buffer, reduced in thread order, so the result is
// deterministic for a given thread count.
#include <algorithm>
#include <cmath>

#include "fourpop/kernel/smoothing_kernel.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/sph/artificial_stress.hpp"
#include "fourpop/sph/artificial_viscosity.hpp"
#include "fourpop/sph/deviatoric_stress.hpp"
#include "fourpop/sph/solid_body_rates.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fourpop {
namespace {

// No eigenvalue of σ is positive when every Gershgorin disc lies in (−∞, 0]: then R = 0 exactly
// (artificial_stress returns zero), and the eigen-decomposition is skipped (compressed dust).
bool certainly_not_tensile(const SymmetricTensor& s) {
  return s.xx + std::abs(s.xy) + std::abs(s.xz) <= 0 &&
         s.yy + std::abs(s.xy) + std::abs(s.yz) <= 0 && s.zz + std::abs(s.xz) + std::abs(s.yz) <= 0;
}

struct Flags {
  bool tensile, exponent_four, balsara;
  double exponent, alpha, beta, half_support;
};

// One pass over the half list. kGradient: ∇v (and so continuity); kMomentum: the three parts
// of dv/dt and max |μ|. Row i's own sums stay in registers; j's are added to the thread's buffer.
template <class K, bool kGradient, bool kMomentum, bool kTensile, bool kBalsara>
void pair_pass(const NeighbourList& list, const PairInput* in, const std::uint8_t* has_r,
               const double* vf, const Flags& f, std::size_t begin, std::size_t end,
               PairSums* out) {
  const bool exponent_four = f.exponent_four;
  const double exponent = f.exponent, alpha = f.alpha, beta = f.beta;
  const double half_support = f.half_support;
  const std::uint64_t* offsets = list.offsets.data();
  const std::uint32_t* neighbours = list.neighbours.data();
  for (std::size_t i = begin; i < end; ++i) {
    const PairInput& a = in[i];
    PairSums own{};
    for (std::uint64_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::uint32_t j = neighbours[k];
      const PairInput& b = in[j];
      const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
      const double r2 = dx * dx + dy * dy + dz * dz;
      // The skin's extra pairs: outside the support |r| < 2h̄ (the cell list's own test).
      const double support = half_support * (a.h + b.h);
      if (!(r2 < support * support)) continue;
      const double r = std::sqrt(r2);
      const double hij = 0.5 * (a.h + b.h);
      const double inv_h = 1.0 / hij;
      const double q = r * inv_h;
      const double inv_h2 = inv_h * inv_h;
      // ∇_i W_ij = F r_ij, ∇_j W_ji = −F r_ij.
      const double F = K::norm * inv_h2 * inv_h2 * inv_h * K::shape_slope_over_q(q);
      const double dvx = a.vx - b.vx, dvy = a.vy - b.vy, dvz = a.vz - b.vz;
      PairSums& o = out[j];
      if constexpr (kGradient) {
        // docs/model.md §4, (∂v_a/∂x_b)_i = Σ_j (m_j/ρ_j)(v_j − v_i)_a ∂_b W_ij; from j's side both
        // v_ji and r_ji change sign, so the pair product P is shared and only m/ρ differs.
        const double P[9] = {F * dvx * dx, F * dvx * dy, F * dvx * dz, F * dvy * dx, F * dvy * dy,
                             F * dvy * dz, F * dvz * dx, F * dvz * dy, F * dvz * dz};
        for (int c = 0; c < 9; ++c) {
          own.g[c] -= b.volume * P[c];
          o.g[c] -= a.volume * P[c];
        }
      }
      if constexpr (kMomentum) {
        // docs/model.md §4, momentum: every pair quantity is symmetric in i and j, the pair force
        // antisymmetric (j gets −(m_i F)(…)·r_ij where i gets +(m_j F)(…)·r_ij).
        double mu;
        double viscosity =
            monaghan_viscosity(dvx * dx + dvy * dy + dvz * dz, r2, hij, 0.5 * (a.c + b.c),
                               0.5 * (a.rho + b.rho), alpha, beta, mu);
        if constexpr (kBalsara) viscosity *= 0.5 * (vf[i] + vf[j]);
        own.mu = std::max(own.mu, -mu);
        o.mu = std::max(o.mu, -mu);
        const double si = b.mass * F, sj = a.mass * F;
        const double txx = a.s[0] + b.s[0], tyy = a.s[1] + b.s[1], tzz = a.s[2] + b.s[2];
        const double txy = a.s[3] + b.s[3], txz = a.s[4] + b.s[4], tyz = a.s[5] + b.s[5];
        const double ux = txx * dx + txy * dy + txz * dz;
        const double uy = txy * dx + tyy * dy + tyz * dz;
        const double uz = txz * dx + tyz * dy + tzz * dz;
        own.as[0] += si * ux, own.as[1] += si * uy, own.as[2] += si * uz;
        o.as[0] -= sj * ux, o.as[1] -= sj * uy, o.as[2] -= sj * uz;
        // A pair with R_i + R_j = 0 (both compressed, the common case in a collision) adds
        // nothing: skip the two kernel evaluations of its weight.
        if (kTensile && (has_r[i] | has_r[j])) {
          // f_ij = W(r)/W(Δp_ij) = w(q)/w(Δp_ij/h̄), Δp_ij the pair-mean current spacing.
          const double ratio = K::shape(q) / K::shape(0.5 * (a.spacing + b.spacing) * inv_h);
          const double ratio2 = ratio * ratio;
          const double w = exponent_four ? ratio2 * ratio2 : std::pow(ratio, exponent);
          const double qxx = w * (a.r[0] + b.r[0]), qyy = w * (a.r[1] + b.r[1]);
          const double qzz = w * (a.r[2] + b.r[2]), qxy = w * (a.r[3] + b.r[3]);
          const double qxz = w * (a.r[4] + b.r[4]), qyz = w * (a.r[5] + b.r[5]);
          const double wx = qxx * dx + qxy * dy + qxz * dz;
          const double wy = qxy * dx + qyy * dy + qyz * dz;
          const double wz = qxz * dx + qyz * dy + qzz * dz;
          own.at[0] += si * wx, own.at[1] += si * wy, own.at[2] += si * wz;
          o.at[0] -= sj * wx, o.at[1] -= sj * wy, o.at[2] -= sj * wz;
        }
        const double vi = si * viscosity, vj = sj * viscosity;
        own.av[0] -= vi * dx, own.av[1] -= vi * dy, own.av[2] -= vi * dz;
        o.av[0] += vj * dx, o.av[1] += vj * dy, o.av[2] += vj * dz;
      }
    }
    PairSums& mine = out[i];
    for (int c = 0; c < 9; ++c) mine.g[c] += own.g[c];
    for (int c = 0; c < 3; ++c) {
      mine.as[c] += own.as[c];
      mine.at[c] += own.at[c];
      mine.av[c] += own.av[c];
    }
    mine.mu = std::max(mine.mu, own.mu);
  }
}

// Runs one pair pass on `threads` threads (static contiguous row blocks, thread t into buffer t)
// and reduces the buffers into buffer 0 in thread order.
template <class K, bool kGradient, bool kMomentum>
void run_pass(const NeighbourList& list, const Flags& f, int threads, SphWorkspace& w) {
  const std::size_t n = list.particles();
  const std::size_t team = std::size_t(std::max(threads, 1));
  w.sums.resize(team * n);
#pragma omp parallel num_threads(int(team))
  {
#ifdef _OPENMP
    const std::size_t t = std::size_t(omp_get_thread_num());
#else
    const std::size_t t = 0;
#endif
    PairSums* out = w.sums.data() + t * n;
    std::fill(out, out + n, PairSums{});  // each thread clears its own buffer
    const std::size_t begin = n * t / team, end = n * (t + 1) / team;
    auto pass = [&]<bool kTensile, bool kBalsara>() {
      pair_pass<K, kGradient, kMomentum, kTensile, kBalsara>(list, w.gathered.data(),
                                                             w.has_artificial_stress.data(),
                                                             w.balsara.data(), f, begin, end, out);
    };
    if (f.tensile) {
      if (f.balsara)
        pass.template operator()<true, true>();
      else
        pass.template operator()<true, false>();
    } else {
      if (f.balsara)
        pass.template operator()<false, true>();
      else
        pass.template operator()<false, false>();
    }
#pragma omp barrier
    if (team > 1) {
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        PairSums& s = w.sums[i];
        for (std::size_t u = 1; u < team; ++u) {
          const PairSums& o = w.sums[u * n + i];
          for (int c = 0; c < 9; ++c) s.g[c] += o.g[c];
          for (int c = 0; c < 3; ++c) {
            s.as[c] += o.as[c];
            s.at[c] += o.at[c];
            s.av[c] += o.av[c];
          }
          s.mu = std::max(s.mu, o.mu);
        }
      }
    }
  }
}

}  // namespace

void solid_body_rates(const ParticleSet& p, const MaterialParameters& material,
                      const NeighbourList& half_list, double support_factor,
                      const SphOptions& options, std::span<const std::uint8_t> prescribed,
                      int threads, SphWorkspace& w, SphRates& rates) {
  const std::size_t n = p.size();
  rates.resize(n);
  w.gathered.resize(n);
  w.has_artificial_stress.resize(n);
  if (options.balsara_switch) w.balsara.resize(n);
  w.shear_modulus.resize(n);
  w.velocity_gradient.resize(n);
  const Flags f{options.tensile_correction && options.tensile_epsilon > 0,
                options.tensile_exponent == 4.0,
                options.balsara_switch,
                options.tensile_exponent,
                options.viscosity_alpha,
                options.viscosity_beta,
                0.5 * support_factor};
  const double matrix_density = material.matrix_density_kgpm3;
  auto is_prescribed = [&](std::size_t i) { return !prescribed.empty() && prescribed[i]; };

  // Per particle, from the state alone: c_l, σ/ρ², R, Δp (as in stress_rates_and_stress_terms
  // and continuity_and_velocity_gradient), gathered with x, v, m, h into one record.
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    const double rho = p.density[i];
    const double phi = rho / matrix_density;  // docs/model.md §2, φ = ρ/ρ_s
    const double bulk = bulk_modulus(phi, material);
    const double shear = material.shear_to_bulk_ratio * bulk;  // = shear_modulus(φ), one pow
    w.shear_modulus[i] = shear;
    const double c = std::sqrt((bulk + 4.0 * shear / 3.0) / rho);  // c_l
    rates.sound_speed[i] = c;
    PairInput& g = w.gathered[i];
    g.x = p.x[i], g.y = p.y[i], g.z = p.z[i], g.h = p.smoothing_length[i];
    g.vx = p.vx[i], g.vy = p.vy[i], g.vz = p.vz[i];
    g.mass = p.mass[i], g.rho = rho, g.volume = p.mass[i] / rho, g.c = c;
    // σ = −p I + S (docs/model.md §2), divided by ρ² for the momentum equation.
    const double sxx = p.sxx[i], syy = p.syy[i], szz = -sxx - syy;
    const SymmetricTensor sigma{-p.pressure[i] + sxx,
                                -p.pressure[i] + syy,
                                -p.pressure[i] + szz,
                                p.sxy[i],
                                p.sxz[i],
                                p.syz[i]};
    const double inv_rho2 = 1.0 / (rho * rho);
    g.s[0] = sigma.xx * inv_rho2, g.s[1] = sigma.yy * inv_rho2, g.s[2] = sigma.zz * inv_rho2;
    g.s[3] = sigma.xy * inv_rho2, g.s[4] = sigma.xz * inv_rho2, g.s[5] = sigma.yz * inv_rho2;
    SymmetricTensor r{};
    if (f.tensile && !certainly_not_tensile(sigma) &&
        !(options.tensile_scope == TensileCorrectionScope::elastic &&
          at_tensile_yield(p.pressure[i], phi, material)))
      r = artificial_stress(sigma, rho, options.tensile_epsilon);
    g.r[0] = r.xx, g.r[1] = r.yy, g.r[2] = r.zz, g.r[3] = r.xy, g.r[4] = r.xz, g.r[5] = r.yz;
    w.has_artificial_stress[i] =
        r.xx != 0 || r.yy != 0 || r.zz != 0 || r.xy != 0 || r.xz != 0 || r.yz != 0;
    // docs/model.md §4: the artificial stress weight at the current spacing Δp = (m/ρ)^(1/3).
    g.spacing = f.tensile ? std::cbrt(p.mass[i] / rho) : 0.0;
  }

  // ∇v (and in the same pass the momentum equation, unless the Balsara factor needs ∇v first).
  with_kernel(options.kernel, [&](auto kernel) {
    using K = decltype(kernel);
    if (f.balsara)
      run_pass<K, true, false>(half_list, f, threads, w);
    else
      run_pass<K, true, true>(half_list, f, threads, w);
  });

  // Per particle: continuity, Balsara factor, Hooke + Jaumann dS/dt (docs/model.md §2, §4).
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    const PairSums& s = w.sums[i];
    VelocityGradient& g = w.velocity_gradient[i];
    const bool fixed = is_prescribed(i);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) g.g[a][b] = fixed ? 0.0 : s.g[3 * a + b];
    if (fixed) {
      rates.density_rate[i] = 0;
      rates.sxx_rate[i] = rates.syy_rate[i] = rates.sxy_rate[i] = rates.sxz_rate[i] =
          rates.syz_rate[i] = 0;
    } else {
      // docs/model.md §4, continuity: dρ_i/dt = −ρ_i tr(∇v)_i.
      rates.density_rate[i] = -p.density[i] * (g.g[0][0] + g.g[1][1] + g.g[2][2]);
      const Deviator dev{p.sxx[i], p.syy[i], p.sxy[i], p.sxz[i], p.syz[i]};
      const Deviator ds = jaumann_stress_rate(g, dev, w.shear_modulus[i]);
      rates.sxx_rate[i] = ds.xx, rates.syy_rate[i] = ds.yy, rates.sxy_rate[i] = ds.xy;
      rates.sxz_rate[i] = ds.xz, rates.syz_rate[i] = ds.yz;
    }
    if (f.balsara) {
      // ∇·v = tr g, |∇×v| from the antisymmetric part of g[a][b] = ∂v_a/∂x_b.
      const double cx = g.g[2][1] - g.g[1][2], cy = g.g[0][2] - g.g[2][0];
      const double cz = g.g[1][0] - g.g[0][1];
      w.balsara[i] =
          balsara_factor(g.g[0][0] + g.g[1][1] + g.g[2][2], std::sqrt(cx * cx + cy * cy + cz * cz),
                         rates.sound_speed[i], p.smoothing_length[i]);
    }
  }

  if (f.balsara)
    with_kernel(options.kernel, [&](auto kernel) {
      run_pass<decltype(kernel), false, true>(half_list, f, threads, w);
    });

    // dv/dt = stress + (artificial stress + viscosity) parts, and the power m_i v_i·a_i of each
    // (docs/physics.md, energy channels), as momentum_equation forms them.
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    if (is_prescribed(i)) {
      rates.ax[i] = rates.ay[i] = rates.az[i] = 0;
      rates.max_viscous_mu[i] = 0;
      rates.viscous_power[i] = rates.tensile_power[i] = rates.stress_power[i] = 0;
      continue;
    }
    const PairSums& s = w.sums[i];
    const double ax = s.as[0] + (s.at[0] + s.av[0]);
    const double ay = s.as[1] + (s.at[1] + s.av[1]);
    const double az = s.as[2] + (s.at[2] + s.av[2]);
    rates.ax[i] = ax, rates.ay[i] = ay, rates.az[i] = az;
    rates.max_viscous_mu[i] = s.mu;
    const double mi = p.mass[i], vx = p.vx[i], vy = p.vy[i], vz = p.vz[i];
    rates.viscous_power[i] = mi * (vx * s.av[0] + vy * s.av[1] + vz * s.av[2]);
    rates.tensile_power[i] = mi * (vx * s.at[0] + vy * s.at[1] + vz * s.at[2]);
    rates.stress_power[i] =
        mi * (vx * ax + vy * ay + vz * az) - rates.viscous_power[i] - rates.tensile_power[i];
  }
}

}  // namespace fourpop
