// The restitution sampler (core/src/run/restitution_sampler.hpp): its extremes come from samples
// at most an eighth of a sound crossing apart, so a ringing that the ~200 history samples over a
// long cap see only four times a period is still read at its peak.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fourpop/material/material_parameters.hpp"
#include "run/restitution_sampler.hpp"

namespace fourpop {
namespace {

const MaterialParameters kSio2 = material_preset(kDefaultMaterialPreset);
constexpr double kV0 = 1.0, kPhi = 0.35;

// One target particle at rest and one projectile particle 1 m away (far outside each other's
// support: no neck), the projectile approaching along −x at v0.
ParticleSet two_bodies() {
  ParticleSet p;
  p.resize(2);
  for (std::size_t i = 0; i < 2; ++i) {
    p.x[i] = double(i);
    p.mass[i] = 1.0;
    p.density[i] = kPhi * kSio2.matrix_density_kgpm3;
    p.smoothing_length[i] = 0.01;
    p.history.reference_filling_factor[i] = kPhi;
    p.body[i] = std::uint8_t(i == 0 ? BodyId::target : BodyId::projectile);
    p.id[i] = std::uint32_t(i);
  }
  p.vx[1] = -kV0;
  return p;
}

TEST(RestitutionSampler, TheExtremesIntervalIsAnEighthOfACrossingOrTheHistorysIfShorter) {
  EXPECT_DOUBLE_EQ(RestitutionSampler::extremes_interval(1.7, 0.0112), 0.0112 / 8);
  EXPECT_DOUBLE_EQ(RestitutionSampler::extremes_interval(0.01, 0.0112), 0.01 / 200);
  EXPECT_DOUBLE_EQ(RestitutionSampler::extremes_interval(1.7, 0.0), 1.7 / 200);
}

TEST(RestitutionSampler, ARingingSampledFourTimesAPeriodByTheHistoryIsReadAtItsPeak) {
  // e(t) = A sin(2π t/P + π/4) with P four history intervals: the history samples it at
  // ±A/√2 only; the extremes samples, Δ = crossing/8 apart (taken at the first step at or past
  // each due time, so at most Δ + dt apart), read a sinusoid's peak to cos(π (Δ + dt)/P).
  // Five periods, stepped finely enough that the history's sampling drift (up to a step a
  // sample) leaves its phases within half a degree of ±π/4.
  constexpr double kEnd = 1.0, kCrossing = 0.008, kDt = 1e-6, kAmplitude = 0.07;
  constexpr double kPeriod = 4 * kEnd / 200, kLast = 5 * kPeriod;
  const ParticleSet initial = two_bodies();
  RestitutionSampler sampler(initial, kSio2, kV0, kEnd, kCrossing, 2.0, 1);
  ParticleSet p = initial;
  SimulationDiagnostics d;
  const double pi = std::acos(-1.0);
  for (int k = 0; k * kDt <= kLast; ++k) {
    const double t = k * kDt;
    p.vx[1] = kV0 * kAmplitude * std::sin(2 * pi * t / kPeriod + pi / 4);  // e = V_p,x / v0
    sampler.observe(t, p, {}, d);
  }
  d.stored_elastic_energy_j = 0;
  sampler.finish(p, {}, d);

  ASSERT_GE(d.restitution_history.size(), 20u);
  double history_peak = -INFINITY;
  for (const auto& [time, e] : d.restitution_history) history_peak = std::max(history_peak, e);
  EXPECT_LT(history_peak, 0.72 * kAmplitude);  // what the history alone reads: A/√2
  const double spacing = RestitutionSampler::extremes_interval(kEnd, kCrossing) + kDt;
  EXPECT_GE(d.peak_restitution, kAmplitude * std::cos(pi * spacing / kPeriod));
  EXPECT_LE(d.peak_restitution, kAmplitude * (1 + 1e-12));
  EXPECT_DOUBLE_EQ(d.restitution, p.vx[1] / kV0);
  // No sample had a neck, so the neck extremes stay 0.
  EXPECT_EQ(d.neck_min_pressure_over_tensile_strength, 0);
  EXPECT_EQ(d.neck_max_tension_over_tensile_strength, 0);
}

}  // namespace
}  // namespace fourpop
