#pragma once
// The adaptive time-step limits (MODEL.md §4; choices in docs/numerics.md).
#include <cstddef>
#include <cstdint>
#include <span>

#include "fourpop/material/material_parameters.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"
#include "fourpop/sph/solid_body_rates.hpp"

namespace fourpop {

enum class TimeStepLimiter { courant, force, density_change, stress_change };

const char* limiter_name(TimeStepLimiter limiter);

struct TimeStepLimit {
  double dt_s = 0;
  std::size_t particle = 0;  // index of the particle that sets the limit
  TimeStepLimiter limiter = TimeStepLimiter::courant;
};

// Per particle the smallest of
//   Courant   C h / (c_l + 0.6 (α c_l + β max_j μ_ij))       (Monaghan 1992, viscous signal terms)
//   force     C sqrt(h / |a|)
//   density   δ ρ / |dρ/dt|
//   stress    δ_S (sqrt(3 J2(S)) + Y(φ)) / sqrt(3 J2(dS/dt)) (von Mises measure, floor = strength)
// with C = numerics.courant_factor, δ = numerics.max_relative_change and
// δ_S = numerics.max_stress_change; the minimum over the
// particles not flagged in `prescribed`.
TimeStepLimit time_step_limit(const ParticleSet& particles, const SphRates& rates,
                              const MaterialParameters& material, const Numerics& numerics,
                              std::span<const std::uint8_t> prescribed, int threads);

}  // namespace fourpop
