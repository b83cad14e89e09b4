#pragma once
// The power-law population's cumulative mass distribution and its fit (docs/model.md §6):
//   m_cum(m_f) = Σ_{m < m_f} m / m_pw,  fitted by  m_cum = (m̂_f / μ_pw)^κ,
// with m̂_f = m_f / m_pw and μ_pw the most massive member over m_pw. μ_pw is fixed by that
// definition, so κ is the one free parameter: a least-squares slope through the model's anchor
// point (ln μ_pw, 0) in log–log.
#include <cstdint>
#include <span>
#include <vector>

#include "fourpop/analysis/outcome.hpp"

namespace fourpop {

struct PowerLawFitOptions {
  // Fit range rule: distinct fragment masses m_f with m_f >= m_max · 10^(−fit_decades), m_max the
  // most massive member; points with m_cum = 0 (the lightest fragment) are left out, as ln 0 is.
  double fit_decades = 1.0;
  std::uint32_t min_points = 3;  // fewer points in the range: valid = false, κ = 0
};

// One point of the cumulative distribution, at a distinct fragment mass.
struct CumulativeMassPoint {
  double fragment_mass_kg = 0;
  double cumulative_fraction = 0;  // m_cum(m_f): mass fraction in strictly lighter fragments
};

// The cumulative distribution at every distinct fragment mass, ascending.
std::vector<CumulativeMassPoint> cumulative_mass_distribution(
    std::span<const double> fragment_masses_kg);

// Fits the distribution of `fragment_masses_kg` (any order). The result's fragment_masses_kg
// holds them descending.
PowerLawFit fit_power_law(std::span<const double> fragment_masses_kg,
                          const PowerLawFitOptions& options = {});

}  // namespace fourpop
