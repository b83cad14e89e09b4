#pragma once
// Mass transfer (docs/model.md §8): projectile-origin mass in the largest fragment and
// target-origin mass in the second largest, from the BodyId every particle carries (docs/model.md
// §5). "Projectile" and "target" are the bodies as the spec names them, not the m_t >= m_p renaming
// of the classification.
#include "fourpop/analysis/four_populations.hpp"
#include "fourpop/analysis/outcome.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// Mass of the particles in `members` that came from `body`.
double body_mass_in(const ParticleSet& particles, std::span<const std::uint32_t> members,
                    BodyId body);

MassTransfer mass_transfer(const ParticleSet& particles, const PopulationAnalysis& populations);

}  // namespace fourpop
