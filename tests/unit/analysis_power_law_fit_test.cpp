// The power-law fit of the cumulative mass distribution (docs/model.md §6): recovery of a known κ
// from fragments sampled from a known distribution, the definition of m_cum on a hand-worked
// example, and the validity rule.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fourpop/analysis/power_law_fit.hpp"

namespace fourpop {
namespace {

double uniform(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * 0x1p-53;
}

// Fragment masses whose cumulative mass fraction is (m/m_max)^κ on (m_min, m_max]: the number
// density is dN/dm ∝ m^(κ−2), sampled by inverting its cumulative count.
std::vector<double> sample_power_law(double kappa, double m_min, double m_max, int n,
                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double a = kappa - 1;  // dN/dm ∝ m^(a−1), N(<m) ∝ m^a − m_min^a
  std::vector<double> masses(n);
  for (double& m : masses) {
    const double u = uniform(rng);
    m = std::pow(std::pow(m_min, a) + u * (std::pow(m_max, a) - std::pow(m_min, a)), 1 / a);
  }
  return masses;
}

TEST(PowerLawFit, RecoversKnownKappaFromSampledFragments) {
  // Tolerance from the sample size: the slope of a log–log fit over n points whose ln m_cum scatter
  // by O(1/√n_above) has a standard error of order κ/√n (a single seed is checked at 4σ, the
  // mean of 20 independent seeds at 4σ/√20). For κ = 0.8, 20000 fragments put about 290 in the
  // fitted upper decade (σ ≈ 0.047); for κ = 1.5, about 13600 (σ ≈ 0.013).
  constexpr int kSeeds = 20, kFragments = 20000;
  for (const double kappa : {0.8, 1.5}) {
    SCOPED_TRACE(kappa);
    double sum = 0, sigma_sum = 0;
    for (int seed = 0; seed < kSeeds; ++seed) {
      // m_min/m_max = 1e-8: the cut-off changes m_cum in the fitted decade by ~(1e-7)^κ.
      const PowerLawFit fit =
          fit_power_law(sample_power_law(kappa, 1e-8, 1.0, kFragments, 1000 + seed));
      ASSERT_TRUE(fit.valid);
      const double sigma = kappa / std::sqrt(static_cast<double>(fit.fit_points));
      EXPECT_NEAR(fit.kappa, kappa, 4 * sigma) << "seed " << seed;
      EXPECT_GT(fit.r_squared, 0.9);
      EXPECT_NEAR(fit.fit_max_mass_kg, fit.fragment_masses_kg.front(), 0);
      EXPECT_GE(fit.fit_min_mass_kg, 0.1 * fit.fit_max_mass_kg);
      sum += fit.kappa;
      sigma_sum += sigma;
    }
    EXPECT_NEAR(sum / kSeeds, kappa, 4 * (sigma_sum / kSeeds) / std::sqrt(kSeeds));
  }
}

TEST(PowerLawFit, CumulativeDistributionCountsStrictlyLighterMass) {
  // Masses {1, 1, 2, 4, 4} (m_pw = 12): m_cum(1) = 0, m_cum(2) = 2/12, m_cum(4) = 4/12.
  const std::vector<double> masses{4, 1, 2, 4, 1};
  const auto points = cumulative_mass_distribution(masses);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].fragment_mass_kg, 1);
  EXPECT_EQ(points[0].cumulative_fraction, 0);
  EXPECT_DOUBLE_EQ(points[1].cumulative_fraction, 2.0 / 12);
  EXPECT_DOUBLE_EQ(points[2].cumulative_fraction, 4.0 / 12);
  const PowerLawFit fit = fit_power_law(masses);
  EXPECT_DOUBLE_EQ(fit.mu_pw, 4.0 / 12);
  EXPECT_EQ(fit.fragment_masses_kg, (std::vector<double>{4, 4, 2, 1, 1}));
  // Upper decade (m >= 0.4): m = 1, 2, 4, but m_cum(1) = 0 cannot enter a log fit: 2 points.
  EXPECT_EQ(fit.fit_points, 2u);
  EXPECT_FALSE(fit.valid);
}

TEST(PowerLawFit, SlopeOfAHandWorkedSet) {
  // Masses {1, 2, 3, 4, 10}, m_pw = 20, fit over everything (3 decades): points at m = 2, 3, 4, 10
  // with m_cum = 1/20, 3/20, 6/20, 10/20; κ = Σ x y / Σ x² with x = ln(m/10), y = ln m_cum.
  PowerLawFitOptions options;
  options.fit_decades = 3;
  const PowerLawFit fit = fit_power_law(std::vector<double>{10, 4, 3, 2, 1}, options);
  ASSERT_TRUE(fit.valid);
  EXPECT_EQ(fit.fit_points, 4u);
  double sxy = 0, sxx = 0;
  for (const auto& [m, c] : {std::pair{2.0, 1.0}, {3.0, 3.0}, {4.0, 6.0}, {10.0, 10.0}}) {
    sxy += std::log(m / 10) * std::log(c / 20);
    sxx += std::log(m / 10) * std::log(m / 10);
  }
  EXPECT_NEAR(fit.kappa, sxy / sxx, 1e-14);
  EXPECT_DOUBLE_EQ(fit.mu_pw, 0.5);
  EXPECT_EQ(fit.fit_min_mass_kg, 2);
  EXPECT_EQ(fit.fit_max_mass_kg, 10);
}

TEST(PowerLawFit, EmptyPopulationIsInvalidAndZero) {
  const PowerLawFit fit = fit_power_law(std::vector<double>{});
  EXPECT_FALSE(fit.valid);
  EXPECT_EQ(fit.kappa, 0);
  EXPECT_EQ(fit.mu_pw, 0);
  EXPECT_THROW(fit_power_law(std::vector<double>{1, -1}), std::invalid_argument);
}

}  // namespace
}  // namespace fourpop
