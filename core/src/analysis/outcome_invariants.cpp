#include "fourpop/analysis/outcome_invariants.hpp"

#include <algorithm>
#include <cmath>

#include "fourpop/analysis/compensated_sum.hpp"
#include "fourpop/error.hpp"
#include "fourpop/number_text.hpp"

namespace fourpop {
namespace {

[[noreturn]] void violated(const std::string& what) {
  throw InvariantViolation("outcome invariant violated: " + what);
}

void require_close(double a, double b, double scale, double tolerance, const std::string& what) {
  if (!(std::abs(a - b) <= tolerance * scale)) {
    violated(what + " (" + number_text(a, 17) + " vs " + number_text(b, 17) +
             ", relative difference " + number_text(std::abs(a - b) / scale, 17) + " > " +
             number_text(tolerance, 17) + ")");
  }
}

void check_population(const Population& p, const char* name) {
  const std::string n(name);
  const double values[] = {p.mass_kg,
                           p.filling_factor_mean,
                           p.filling_factor_min,
                           p.filling_factor_max,
                           p.translational_energy_j,
                           p.rotational_energy_j,
                           p.vibrational_energy_j,
                           p.speed_mps,
                           p.radius_m,
                           p.projectile_fraction};
  for (const double v : values) {
    if (!std::isfinite(v) || v < 0) violated(n + ": a quantity is negative or not finite");
  }
  if ((p.particles == 0) != (p.fragments == 0) || (p.particles == 0) != (p.mass_kg == 0)) {
    violated(n + ": mass, particles and fragments must be all zero or all positive");
  }
  if (p.particles < p.fragments) violated(n + ": fewer particles than fragments");
  if (p.projectile_fraction > 1) violated(n + ": projectile fraction above 1");
  if (p.fragments > 0) {
    // Mean of values in [min, max], up to the rounding of a weighted mean.
    const double slack = 1e-12 * p.filling_factor_max;
    if (p.filling_factor_min > p.filling_factor_mean + slack ||
        p.filling_factor_mean > p.filling_factor_max + slack) {
      violated(n + ": filling factor mean outside [min, max]");
    }
  }
}

}  // namespace

void check_outcome_invariants(const Outcome& o, double initial_mass_kg) {
  if (!(initial_mass_kg > 0)) violated("initial mass must be positive");
  check_population(o.largest, "largest");
  check_population(o.second, "second");
  check_population(o.power_law, "power_law");
  check_population(o.sub_resolution, "sub_resolution");

  // Mass: docs/model.md §6 populations partition the final particles; removed ones are counted
  // apart.
  CompensatedSum final_mass;
  for (const double m : {o.largest.mass_kg, o.second.mass_kg, o.power_law.mass_kg,
                         o.sub_resolution.mass_kg, o.removed_mass_kg}) {
    final_mass += m;
  }
  require_close(final_mass.value(), initial_mass_kg, initial_mass_kg, kMassInvariantTolerance,
                "sum of population masses + removed mass = initial mass");
  require_close(o.initial.target_mass_kg + o.initial.projectile_mass_kg, initial_mass_kg,
                initial_mass_kg, kMassInvariantTolerance,
                "target + projectile mass = initial mass");
  if (o.removed_mass_kg < 0) violated("removed mass is negative");

  // Order: sorted by mass.
  if (o.largest.mass_kg < o.second.mass_kg) violated("largest fragment lighter than the second");
  if (o.second.fragments > 1 || o.largest.fragments > 1) {
    violated("largest and second populations hold one fragment each at most");
  }
  if (o.second.fragments == 1 && o.second.particles < 2) {
    violated("a second largest fragment of a single particle must be zero (it is sub-resolution)");
  }
  if (o.sub_resolution.particles != o.sub_resolution.fragments) {
    violated("sub-resolution fragments must be single particles");
  }
  if (o.power_law.particles < 2 * o.power_law.fragments) {
    violated("power-law fragments must have at least two particles");
  }
  const auto& pw_masses = o.power_law_fit.fragment_masses_kg;
  if (pw_masses.size() != o.power_law.fragments) {
    violated("power-law fragment list length differs from the population's fragment count");
  }
  if (!std::is_sorted(pw_masses.begin(), pw_masses.end(), std::greater<>())) {
    violated("power-law fragment masses are not in descending order");
  }
  if (!pw_masses.empty()) {
    if (pw_masses.front() > o.largest.mass_kg)
      violated("a power-law fragment outweighs the largest");
    if (o.second.fragments == 1 && pw_masses.front() > o.second.mass_kg) {
      violated("a power-law fragment outweighs the second largest");
    }
    CompensatedSum pw;
    for (const double m : pw_masses) pw += m;
    require_close(pw.value(), o.power_law.mass_kg, o.power_law.mass_kg, kMassInvariantTolerance,
                  "power-law fragment masses add up to the population mass");
  }
  if (!o.power_law_filling_factor.mass_kg.empty()) {
    CompensatedSum binned;
    for (const double m : o.power_law_filling_factor.mass_kg) binned += m;
    require_close(binned.value(), o.power_law.mass_kg, o.power_law.mass_kg, kMassInvariantTolerance,
                  "filling-factor histogram holds the power-law mass");
  } else if (o.power_law.fragments > 0) {
    violated("power-law population without a filling-factor histogram");
  }

  // Counts.
  const std::uint64_t particles =
      o.largest.particles + o.second.particles + o.power_law.particles + o.sub_resolution.particles;
  if (particles != o.final_particles) {
    violated("population particles (" + std::to_string(particles) + ") != final particles (" +
             std::to_string(o.final_particles) + ")");
  }
  if ((o.final_particles > 0) != (o.largest.fragments == 1)) {
    violated("a largest fragment exists exactly when particles remain");
  }
  const std::uint64_t multi =
      (o.largest.particles >= 2 ? 1 : 0) + o.second.fragments + o.power_law.fragments;
  if (o.fragments.size() != multi) {
    violated("fragment records (" + std::to_string(o.fragments.size()) +
             ") != fragments of two or more particles (" + std::to_string(multi) + ")");
  }
  for (std::size_t k = 1; k < o.fragments.size(); ++k) {
    if (o.fragments[k].mass_kg > o.fragments[k - 1].mass_kg) {
      violated("fragment records are not in descending mass order");
    }
  }

  // Energy (docs/model.md §7): final is the population sum plus removed; dissipated the difference.
  const EnergyBudget& e = o.energy;
  for (const double v : {e.initial_j, e.final_j, e.lab_initial_j, e.lab_final_j, e.removed_j}) {
    if (!std::isfinite(v) || v < 0) violated("an energy is negative or not finite");
  }
  CompensatedSum population_energy;
  for (const Population* p : {&o.largest, &o.second, &o.power_law, &o.sub_resolution}) {
    population_energy += p->translational_energy_j;
    population_energy += p->rotational_energy_j;
    population_energy += p->vibrational_energy_j;
  }
  population_energy += e.removed_j;
  const double energy_scale = std::max({e.initial_j, e.final_j, 1e-300});
  require_close(population_energy.value(), e.final_j, energy_scale, kEnergyInvariantTolerance,
                "final energy = sum of population energies + removed");
  require_close(e.initial_j - e.final_j, e.dissipated_j, energy_scale, kEnergyInvariantTolerance,
                "dissipated = initial - final (centre-of-mass frame)");
  const double lab_scale = std::max({e.lab_initial_j, e.lab_final_j, 1e-300});
  require_close(e.lab_initial_j - e.lab_final_j, e.lab_dissipated_j, lab_scale,
                kEnergyInvariantTolerance, "dissipated = initial - final (lab frame)");

  // Mass transfer.
  const MassTransfer& t = o.mass_transfer;
  if (t.projectile_mass_in_largest_kg < 0 ||
      t.projectile_mass_in_largest_kg > o.largest.mass_kg * (1 + kMassInvariantTolerance)) {
    violated("projectile mass in the largest fragment outside [0, m1]");
  }
  if (t.target_mass_in_second_kg < 0 ||
      t.target_mass_in_second_kg > o.second.mass_kg * (1 + kMassInvariantTolerance)) {
    violated("target mass in the second fragment outside [0, m2]");
  }
}

}  // namespace fourpop
