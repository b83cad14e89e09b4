#include "fourpop/analysis/mass_transfer.hpp"

#include <stdexcept>

#include "fourpop/analysis/compensated_sum.hpp"

namespace fourpop {

double body_mass_in(const ParticleSet& particles, std::span<const std::uint32_t> members,
                    BodyId body) {
  if (particles.body.size() != particles.size()) {
    throw std::invalid_argument("mass transfer needs the body id of every particle");
  }
  CompensatedSum mass;
  for (const std::uint32_t i : members) {
    if (particles.body[i] == static_cast<std::uint8_t>(body)) mass += particles.mass[i];
  }
  return mass.value();
}

MassTransfer mass_transfer(const ParticleSet& particles, const PopulationAnalysis& populations) {
  MassTransfer transfer;
  for (std::size_t k = 0; k < populations.fragments.size() && k < 2; ++k) {
    const auto members = populations.members.of(populations.fragments[k].label);
    if (populations.kind[k] == PopulationKind::largest) {
      transfer.projectile_mass_in_largest_kg = body_mass_in(particles, members, BodyId::projectile);
    } else if (populations.kind[k] == PopulationKind::second) {
      transfer.target_mass_in_second_kg = body_mass_in(particles, members, BodyId::target);
    }
  }
  return transfer;
}

}  // namespace fourpop
