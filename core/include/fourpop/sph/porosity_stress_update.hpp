#pragma once
// The per-particle material update after each change of ρ and S (MODEL.md §3): pressure from the
// porosity EOS with plastic history at φ = ρ/ρ_s, then the von Mises limit on S.
#include <cstdint>
#include <span>

#include "fourpop/material/material_parameters.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// Sets p (and limits S) of every particle not flagged in `prescribed`. The history (φ0′, φc±)
// is written back only when `commit_history` is true: trial stages of a step pass false, so a
// rejected or predicted state never changes it (MODEL.md §3).
void update_pressure_and_yield(ParticleSet& particles, const MaterialParameters& material,
                               std::span<const std::uint8_t> prescribed, bool commit_history,
                               int threads);

}  // namespace fourpop
