#include "fourpop/analysis/energy_budget.hpp"

#include <stdexcept>

#include "fourpop/analysis/compensated_sum.hpp"

namespace fourpop {

double kinetic_energy(const ParticleSet& ps, const Vec3& frame) {
  CompensatedSum energy;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double ux = ps.vx[i] - frame[0], uy = ps.vy[i] - frame[1], uz = ps.vz[i] - frame[2];
    energy += 0.5 * ps.mass[i] * (ux * ux + uy * uy + uz * uz);
  }
  return energy.value();
}

Vec3 centre_of_mass_velocity(const ParticleSet& ps) {
  CompensatedSum mass, px, py, pz;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    mass += ps.mass[i];
    px += ps.mass[i] * ps.vx[i];
    py += ps.mass[i] * ps.vy[i];
    pz += ps.mass[i] * ps.vz[i];
  }
  if (!(mass.value() > 0)) {
    throw std::invalid_argument("centre_of_mass_velocity: the particle set has no mass");
  }
  return {px.value() / mass.value(), py.value() / mass.value(), pz.value() / mass.value()};
}

EnergyBudget energy_budget(const ParticleSet& initial, const ParticleSet& final_particles,
                           const ParticleSet& removed, const PopulationAnalysis& populations,
                           const Vec3& v_cm) {
  EnergyBudget budget;
  // docs/model.md §7, initial: kinetic energy of both bodies, translation and spin.
  budget.initial_j = kinetic_energy(initial, v_cm);
  budget.lab_initial_j = kinetic_energy(initial, Vec3{0, 0, 0});
  budget.removed_j = kinetic_energy(removed, v_cm);

  // docs/model.md §7, final: Σ populations (translational + rotational + vibrational) + removed.
  CompensatedSum final_cm;
  for (const Population* p : {&populations.largest, &populations.second, &populations.power_law,
                              &populations.sub_resolution}) {
    final_cm += p->translational_energy_j;
    final_cm += p->rotational_energy_j;
    final_cm += p->vibrational_energy_j;
  }
  final_cm += budget.removed_j;
  budget.final_j = final_cm.value();

  // Lab frame: by König's theorem, E_lab = E_cm + V·P_cm + ½ M V² equals the population sum
  // shifted to the lab; summed directly over the particles here, because the shift cancels large
  // terms (a final state at rest in the lab would come out as a round-off of either sign).
  budget.lab_final_j =
      kinetic_energy(final_particles, Vec3{0, 0, 0}) + kinetic_energy(removed, Vec3{0, 0, 0});

  budget.dissipated_j = budget.initial_j - budget.final_j;  // docs/model.md §7
  budget.lab_dissipated_j = budget.lab_initial_j - budget.lab_final_j;
  return budget;
}

}  // namespace fourpop
