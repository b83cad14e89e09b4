#pragma once
// The per-particle material update after each change of ρ and S (MODEL.md §3): pressure from the
// porosity EOS with plastic history at φ = ρ/ρ_s, then the von Mises limit on S.
#include <cstdint>
#include <span>

#include "fourpop/material/material_parameters.hpp"
#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// The material of a run as the per-particle update needs it: the parameters, the dense end of
// compaction derived from them once, and the von Mises rule of the run's numerics.
struct MaterialUpdate {
  MaterialParameters parameters;
  CompactionLimit compaction;
  VonMisesRule von_mises_rule = VonMisesRule::radial_return;
  MaterialUpdate(const MaterialParameters& m, VonMisesRule rule)
      : parameters(m), compaction(compaction_limit(m)), von_mises_rule(rule) {}
};

// Sets p (and limits S) of every particle not flagged in `prescribed`. The history (φ0′, φc±)
// is written back only when `commit_history` is true: trial stages of a step pass false, so a
// rejected or predicted state never changes it (MODEL.md §3).
void update_pressure_and_yield(ParticleSet& particles, const MaterialUpdate& material,
                               std::span<const std::uint8_t> prescribed, bool commit_history,
                               int threads);

}  // namespace fourpop
