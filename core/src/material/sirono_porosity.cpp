#include "fourpop/material/sirono_porosity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

namespace fourpop {
namespace {

constexpr double kLn10 = std::numbers::ln10;

// The powers of this model are written as exp(y ln x): the EOS runs several times per particle
// and step, and exp and log together cost about half of one std::pow. The result differs from
// std::pow by a few ulp (|y ln x| ≤ ~10 here), far below every tolerance of the model. A small
// whole exponent (the SiO2 dust's γ = 4, so K(φ) and the reset residual's x^(γ−2)) is
// multiplied out instead, by squaring: no exp or log at all, and at most a few ulp as well.
double power(double x, double y) {
  if (x >= 0 && y >= 0 && y <= 16 && y == std::floor(y)) {
    double result = 1, factor = x;
    for (unsigned e = unsigned(y); e != 0; e >>= 1, factor *= factor)
      if (e & 1u) result *= factor;
    return result;
  }
  return std::exp(y * std::log(x));
}

// The bracket u = (φ_max − φ_min)/(φ_max − φ) − 1 of Σ (docs/model.md §3), at φ raised to the
// extension floor φ_min + ε.
double compressive_bracket(double phi, const MaterialParameters& m) {
  const double floor_phi = m.filling_factor_min + m.compressive_extension_width;
  return (m.filling_factor_max - m.filling_factor_min) /
             (m.filling_factor_max - std::max(phi, floor_phi)) -
         1;
}

// A root of f on [lo, hi] with f(lo), f(hi) of opposite signs: Newton steps from `guess`, falling
// back to bisection whenever a step leaves the bracket or fails to halve it (Numerical-Recipes
// style "rtsafe"). f returns {value, derivative}. Converges in a handful of steps for the smooth
// branches of this model, which matters: it runs for every plastic particle on every step.
template <class F>
double safeguarded_newton(F f, double lo, double hi, double guess) {
  auto [f_lo, d_lo] = f(lo);
  (void)d_lo;
  if (f_lo > 0) std::swap(lo, hi);  // keep f(lo) < 0 < f(hi)
  double x = std::clamp(guess, std::min(lo, hi), std::max(lo, hi));
  double step_before = std::abs(hi - lo);
  double step = step_before;
  for (int iteration = 0; iteration < 100; ++iteration) {
    auto [value, slope] = f(x);
    if (value == 0) return x;
    if (value < 0)
      lo = x;
    else
      hi = x;
    const double newton = slope != 0 ? x - value / slope : std::nan("");
    const bool inside = std::isfinite(newton) && (newton - lo) * (newton - hi) < 0;
    if (!inside || std::abs(2 * value) > std::abs(step_before * slope)) {
      step_before = step;
      step = 0.5 * (hi - lo);
      x = lo + step;
    } else {
      step_before = step;
      step = newton - x;
      x = newton;
    }
    if (std::abs(step) <= 1e-15 * std::abs(x)) return x;
  }
  return x;
}

// Walks from `start` in steps growing by 1.5× from `first_step` (signed) until f changes sign or
// `limit` is passed; returns the bracket or {nan, nan}. The walk, rather than one big jump, keeps
// the FIRST crossing of the branch with the strength curve (Σ can be met twice below φ_max).
template <class F>
std::pair<double, double> bracket_first_crossing(F f, double start, double first_step,
                                                 double limit) {
  const double sign_at_start = f(start).first > 0 ? 1.0 : -1.0;
  double previous = start, step = first_step;
  for (int i = 0; i < 200; ++i) {
    double next = previous + step;
    const bool past_limit = first_step > 0 ? next >= limit : next <= limit;
    if (past_limit) next = limit;
    if (f(next).first * sign_at_start <= 0) return {previous, next};
    if (past_limit) break;
    previous = next;
    step *= 1.5;
  }
  return {std::nan(""), std::nan("")};
}

}  // namespace

// docs/model.md §3, Σ(φ), with the constant extension below φ_min + ε and Σ = ∞ from φ_max on.
double compressive_strength(double phi, const MaterialParameters& m) {
  if (phi >= m.filling_factor_max) return std::numeric_limits<double>::infinity();
  return m.compressive_mean_pressure_pa *
         power(compressive_bracket(phi, m), m.compressive_power * kLn10);
}

// d/dφ of docs/model.md §3, Σ(φ).
double compressive_strength_slope(double phi, const MaterialParameters& m) {
  if (phi >= m.filling_factor_max) return std::numeric_limits<double>::infinity();
  if (phi <= m.filling_factor_min + m.compressive_extension_width) return 0.0;
  const double width = m.filling_factor_max - m.filling_factor_min;
  const double gap = m.filling_factor_max - phi;
  const double u = width / gap - 1;
  const double n = m.compressive_power * kLn10;
  return m.compressive_mean_pressure_pa * n * power(u, n - 1) * width / (gap * gap);
}

// docs/model.md §3, T(φ) = −10^(a + b φ) Pa.
double tensile_strength(double phi, const MaterialParameters& m) {
  return -std::exp(kLn10 * (m.tensile_strength_offset + m.tensile_strength_slope * phi));
}

bool at_tensile_yield(double pressure, double filling_factor, const MaterialParameters& m) {
  if (!(pressure < 0)) return false;  // T < 0: no exp for a particle in compression
  const double t = tensile_strength(filling_factor, m);
  return pressure <= t * (1 - 1e-9);
}

namespace {

// sqrt(Σ(φ_Σ) |T(φ_T)|) = sqrt(p_m) exp(½ (Δ ln10 ln u(φ_Σ) + ln10 (a + b φ_T))): one log and one
// exp; +∞ where Σ is.
double strength_root(double phi_sigma, double phi_tension, const MaterialParameters& m) {
  if (phi_sigma >= m.filling_factor_max) return std::numeric_limits<double>::infinity();
  const double exponent =
      m.compressive_power * kLn10 * std::log(compressive_bracket(phi_sigma, m)) +
      kLn10 * (m.tensile_strength_offset + m.tensile_strength_slope * phi_tension);
  return std::sqrt(m.compressive_mean_pressure_pa) * std::exp(0.5 * exponent);
}

}  // namespace

// docs/model.md §3, Y(φ) = sqrt(Σ(φ) |T(φ)|) (it runs at every stress update of every particle).
double shear_strength(double phi, const MaterialParameters& m) {
  return strength_root(phi, phi, m);
}

// Y² = Σ(φ) |T(φ)| >= Σ(lowest) min(|T(lowest)|, |T(highest)|): Σ's bracket u grows with φ and
// Δ >= 0, and |T| = 10^(a + b φ) is monotonic, rising for b >= 0.
double shear_strength_lower_bound(double lowest, double highest, const MaterialParameters& m) {
  return strength_root(lowest, m.tensile_strength_slope >= 0 ? lowest : highest, m);
}

// docs/model.md §3, K(φ) = K0 (φ/φ_RBD)^γ.
double bulk_modulus(double phi, const MaterialParameters& m) {
  return m.bulk_modulus_rbd_pa * power(phi / m.filling_factor_rbd, m.bulk_modulus_exponent);
}

// docs/model.md §3, μ = (μ/K) K(φ).
double shear_modulus(double phi, const MaterialParameters& m) {
  return m.shear_to_bulk_ratio * bulk_modulus(phi, m);
}

// docs/model.md §3, p_el(φ) = K(φ0′) (φ/φ0′ − 1).
double elastic_pressure(double phi, double reference, const MaterialParameters& m) {
  return elastic_pressure(phi, reference, bulk_modulus(reference, m));
}

double elastic_pressure(double phi, double reference, double reference_bulk_modulus) {
  return reference_bulk_modulus * (phi / reference - 1.0);
}

// ∫ p_el(φ) dV per unit mass with V = 1/(ρ_s φ): K(φ0′)/ρ_s ∫ (1/(φ0′ x) − 1/x²) dx.
double elastic_energy_per_mass(double phi, double reference, const MaterialParameters& m) {
  return elastic_energy_per_mass(phi, reference, bulk_modulus(reference, m), m);
}

double elastic_energy_per_mass(double phi, double reference, double reference_bulk_modulus,
                               const MaterialParameters& m) {
  const double strain = (phi - reference) / reference;
  // log1p and the grouped 1/φ − 1/φ0′ keep the O(strain²) result accurate.
  const double bracket = (std::log1p(strain) - strain / (1.0 + strain)) / reference;
  return reference_bulk_modulus / m.matrix_density_kgpm3 * bracket;
}

namespace {

// docs/model.md §3: φc+ solves p_el(φ) = Σ(φ) above φ0′ on the branch through φ0′ with modulus
// k = K(φ0′); +∞ where the branch never meets Σ below φ_max.
double branch_critical_compression(double reference, double k, const MaterialParameters& m) {
  if (!(reference < m.filling_factor_max)) return std::numeric_limits<double>::infinity();
  const double elastic_slope = k / reference;
  auto excess = [&](double phi) {
    return std::pair{elastic_pressure(phi, reference, k) - compressive_strength(phi, m),
                     elastic_slope - compressive_strength_slope(phi, m)};
  };
  const double first_order = reference * compressive_strength(reference, m) / k;
  // Σ is infinite at φ_max: stop just short of it so the bracket test stays finite.
  const double limit = std::nextafter(m.filling_factor_max, 0.0);
  auto [lo, hi] = bracket_first_crossing(excess, reference, 0.5 * first_order, limit);
  if (!std::isfinite(lo)) return std::numeric_limits<double>::infinity();
  return safeguarded_newton(excess, lo, hi, reference + first_order);
}

// φc− solves p_el(φ) = T(φ) below φ0′; 0 where the branch never meets T.
double branch_critical_tension(double reference, double k, const MaterialParameters& m) {
  const double elastic_slope = k / reference;
  auto shortfall = [&](double phi) {
    return std::pair{elastic_pressure(phi, reference, k) - tensile_strength(phi, m),
                     elastic_slope - tensile_strength(phi, m) * m.tensile_strength_slope * kLn10};
  };
  const double first_order = reference * -tensile_strength(reference, m) / k;
  auto [lo, hi] = bracket_first_crossing(shortfall, reference, -0.5 * first_order, 0.0);
  if (!std::isfinite(lo)) return 0.0;
  return safeguarded_newton(shortfall, lo, hi, reference - first_order);
}

// p_el − p as a function of x = φ0′ for the branches through φ, scale (φ x^(γ−1) − x^γ) − p,
// and its slope: the residual of the implicit reset (docs/model.md §3).
auto reset_residual(double phi, double pressure, const MaterialParameters& m) {
  const double gamma = m.bulk_modulus_exponent;
  const double scale = m.bulk_modulus_rbd_pa / power(m.filling_factor_rbd, gamma);
  return [=](double x) {
    const double x_gm2 = power(x, gamma - 2);
    return std::pair{scale * x_gm2 * x * (phi - x) - pressure,
                     scale * x_gm2 * ((gamma - 1) * phi - gamma * x)};
  };
}

// The reset's bracket [lo, hi] and its first-order guess; lo is NaN where no branch passes
// through (φ, p).
struct ResetBracket {
  double lo, hi, guess;
};

template <class Residual>
ResetBracket reset_bracket(double phi, double pressure, const Residual& residual,
                           const MaterialParameters& m) {
  const double gamma = m.bulk_modulus_exponent;
  // Evaluating K at φ (the explicit form) is the first-order guess, accurate to the elastic
  // window (< 1 %); Newton refines it.
  const double guess = phi / (1.0 + pressure / bulk_modulus(phi, m));
  const double first_step = 0.5 * (guess - phi);
  // Compression: the branch family peaks at x = φ(γ−1)/γ, the stiffest branch through φ.
  const double limit = pressure > 0 ? (gamma > 1 ? phi * (gamma - 1) / gamma : 0.0) : 1.0;
  auto [lo, hi] = bracket_first_crossing(residual, phi, first_step, limit);
  return {lo, hi, guess};
}

// Whether some branch passes through (φ, p): the reset's bracket exists (its root then does).
bool reset_exists(double phi, double pressure, const MaterialParameters& m) {
  if (pressure == 0) return true;
  return std::isfinite(reset_bracket(phi, pressure, reset_residual(phi, pressure, m), m).lo);
}

}  // namespace

// docs/model.md §3: φc+ and φc− of the branch through φ0′, both recomputed together.
PorosityHistory branch_history(double reference, const MaterialParameters& m) {
  const double k = bulk_modulus(reference, m);
  return {reference, branch_critical_compression(reference, k, m),
          branch_critical_tension(reference, k, m)};
}

// docs/model.md §3, the implicit reset: K(φ0′)(φ/φ0′ − 1) = p solved for φ0′.
double reference_filling_factor_through(double phi, double pressure, const MaterialParameters& m) {
  if (pressure == 0) return phi;
  const auto residual = reset_residual(phi, pressure, m);
  const ResetBracket bracket = reset_bracket(phi, pressure, residual, m);
  if (!std::isfinite(bracket.lo)) return std::nan("");
  return safeguarded_newton(residual, bracket.lo, bracket.hi, bracket.guess);
}

// docs/model.md §3, the dense end: φ_t solves dΣ/dφ = K(φ0′)/φ0′ on Σ. Below φ_t Σ is the softer of
// the two (the trial branch overshoots it: compaction), above it Σ is the stiffer (the trial
// stays below it: elastic). Where no branch passes through (φ, Σ(φ)) the point is beyond φ_t.
CompactionLimit compaction_limit(const MaterialParameters& m) {
  auto beyond = [&](double phi) {
    const double x = reference_filling_factor_through(phi, compressive_strength(phi, m), m);
    if (!std::isfinite(x)) return true;
    return compressive_strength_slope(phi, m) > bulk_modulus(x, m) / x;
  };
  double lo = m.filling_factor_min + m.compressive_extension_width;
  double hi = std::nextafter(m.filling_factor_max, 0.0);
  for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
    const double mid = 0.5 * (lo + hi);
    (beyond(mid) ? hi : lo) = mid;
  }
  CompactionLimit limit;
  limit.filling_factor = lo;
  limit.pressure = compressive_strength(lo, m);
  limit.branch = branch_history(reference_filling_factor_through(lo, limit.pressure, m), m);
  // Tangent to the convex Σ, the branch lies below Σ everywhere: it never meets it again.
  limit.branch.critical_compression = std::numeric_limits<double>::infinity();
  limit.branch_bulk_modulus = bulk_modulus(limit.branch.reference_filling_factor, m);
  return limit;
}

// docs/model.md §3, initial state: φ0′ = φ, p = 0.
PorosityHistory initial_porosity_history(double phi, const MaterialParameters& m) {
  return branch_history(phi, m);
}

namespace {

// The plastic update onto a strength curve at φ (Σ in compression, T in tension): the branch
// reset through (φ, pressure), whose crossing with that curve is φ itself. Below φ_t a branch
// through a point of Σ is stiffer than Σ there, and below φ a branch through a point of T falls
// while T rises, so the crossing is exact (a search could miss the narrow window above Σ next to
// φ_t). Empty where the implicit reset has no root.
std::optional<PorosityUpdate> plastic_update(double phi, double pressure, PorosityRegime regime,
                                             const PorosityHistory& history, double history_modulus,
                                             const MaterialParameters& m, bool reset_history) {
  // Without the reset only its existence decides the regime: the bracket, no root.
  if (!reset_history) {
    if (!reset_exists(phi, pressure, m)) return std::nullopt;
    return PorosityUpdate{pressure, history, regime, history_modulus};
  }
  const double reference = reference_filling_factor_through(phi, pressure, m);
  if (!std::isfinite(reference)) return std::nullopt;
  // The new branch meets the curve it was reset on at φ itself: only the other crossing is
  // searched.
  const double k = bulk_modulus(reference, m);
  const PorosityHistory reset =
      regime == PorosityRegime::plastic_compaction
          ? PorosityHistory{reference, phi, branch_critical_tension(reference, k, m)}
          : PorosityHistory{reference, branch_critical_compression(reference, k, m), phi};
  return PorosityUpdate{pressure, reset, regime, k};
}

}  // namespace

// docs/model.md §3, p(φ) with plastic history (Geretshauser et al. 2011, Eq. 7), with the dense end
// of docs/model.md §3: compaction ends at φ_t (CompactionLimit).
PorosityUpdate update_porosity(double phi, const PorosityHistory& history,
                               const MaterialParameters& m, const CompactionLimit& limit,
                               bool reset_history) {
  return update_porosity(phi, history, bulk_modulus(history.reference_filling_factor, m), m, limit,
                         reset_history);
}

PorosityUpdate update_porosity(double phi, const PorosityHistory& history, double history_modulus,
                               const MaterialParameters& m, const CompactionLimit& limit,
                               bool reset_history) {
  std::optional<PorosityUpdate> plastic;
  if (phi > history.critical_compression) {
    if (phi <= limit.filling_factor) {
      plastic =
          plastic_update(phi, compressive_strength(phi, m), PorosityRegime::plastic_compaction,
                         history, history_modulus, m, reset_history);
    } else if (history.critical_compression < limit.filling_factor) {
      // The path runs along Σ to φ_t and on along the densest branch.
      return {
          elastic_pressure(phi, limit.branch.reference_filling_factor, limit.branch_bulk_modulus),
          limit.branch, PorosityRegime::plastic_compaction, limit.branch_bulk_modulus};
    }
    // A branch that meets Σ only beyond φ_t (reached through tension resets): Σ is stiffer than
    // it there, so the trial pressure stays below Σ: elastic.
  } else if (phi < history.critical_tension) {
    plastic = plastic_update(phi, tensile_strength(phi, m), PorosityRegime::plastic_expansion,
                             history, history_modulus, m, reset_history);
  }
  if (plastic) return *plastic;
  return {elastic_pressure(phi, history.reference_filling_factor, history_modulus), history,
          PorosityRegime::elastic, history_modulus};
}

}  // namespace fourpop
