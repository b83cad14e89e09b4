#include "fourpop/analysis/power_law_fit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "fourpop/analysis/compensated_sum.hpp"

namespace fourpop {

std::vector<CumulativeMassPoint> cumulative_mass_distribution(
    std::span<const double> fragment_masses_kg) {
  std::vector<double> ascending(fragment_masses_kg.begin(), fragment_masses_kg.end());
  std::sort(ascending.begin(), ascending.end());
  CompensatedSum total;
  for (const double m : ascending) {
    if (!(m > 0) || !std::isfinite(m)) {
      throw std::invalid_argument("cumulative_mass_distribution: fragment masses must be positive");
    }
    total += m;
  }
  std::vector<CumulativeMassPoint> points;
  const double m_pw = total.value();
  CompensatedSum lighter;
  for (std::size_t k = 0; k < ascending.size();) {
    // docs/model.md §6, m_cum(m_f) = Σ_{m < m_f} m / m_pw: equal masses share one point.
    points.push_back({ascending[k], lighter.value() / m_pw});
    const double m_f = ascending[k];
    while (k < ascending.size() && ascending[k] == m_f) lighter += ascending[k++];
  }
  return points;
}

PowerLawFit fit_power_law(std::span<const double> fragment_masses_kg,
                          const PowerLawFitOptions& options) {
  if (!(options.fit_decades > 0)) {
    throw std::invalid_argument("fit_power_law: fit_decades must be positive");
  }
  PowerLawFit fit;
  fit.fragment_masses_kg.assign(fragment_masses_kg.begin(), fragment_masses_kg.end());
  std::sort(fit.fragment_masses_kg.begin(), fit.fragment_masses_kg.end(), std::greater<>());
  if (fit.fragment_masses_kg.empty()) return fit;

  const std::vector<CumulativeMassPoint> points = cumulative_mass_distribution(fragment_masses_kg);
  CompensatedSum total;
  for (const double m : fit.fragment_masses_kg) total += m;
  const double m_pw = total.value();
  const double m_max = fit.fragment_masses_kg.front();
  fit.mu_pw = m_max / m_pw;

  const double lower = m_max * std::pow(10.0, -options.fit_decades);
  std::vector<double> xs, ys;
  for (const CumulativeMassPoint& p : points) {
    if (p.fragment_mass_kg < lower || !(p.cumulative_fraction > 0)) continue;
    // ln m_cum = κ ln(m̂_f / μ_pw) = κ ln(m_f / m_max)
    xs.push_back(std::log(p.fragment_mass_kg / m_max));
    ys.push_back(std::log(p.cumulative_fraction));
    if (fit.fit_points == 0) fit.fit_min_mass_kg = p.fragment_mass_kg;
    fit.fit_max_mass_kg = p.fragment_mass_kg;
    ++fit.fit_points;
  }
  if (fit.fit_points < std::max<std::uint32_t>(options.min_points, 2)) {
    fit.valid = false;
    return fit;
  }
  // Least squares through the origin: κ = Σ x y / Σ x².
  double sxy = 0, sxx = 0, sy = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    sxy += xs[k] * ys[k];
    sxx += xs[k] * xs[k];
    sy += ys[k];
  }
  if (!(sxx > 0)) return fit;  // every point at the top mass: nothing to fit
  fit.kappa = sxy / sxx;
  // Coefficient of determination against the mean of ln m_cum (it can be negative for a
  // distribution that is no power law at all: that is information, not an error).
  const double mean_y = sy / static_cast<double>(ys.size());
  double ss_res = 0, ss_tot = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    ss_res += (ys[k] - fit.kappa * xs[k]) * (ys[k] - fit.kappa * xs[k]);
    ss_tot += (ys[k] - mean_y) * (ys[k] - mean_y);
  }
  fit.r_squared = ss_tot > 0 ? 1.0 - ss_res / ss_tot : (ss_res == 0 ? 1.0 : 0.0);
  fit.valid = true;
  return fit;
}

}  // namespace fourpop
