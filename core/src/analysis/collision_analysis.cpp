#include "fourpop/analysis/collision_analysis.hpp"

#include <algorithm>
#include <cmath>

#include "fourpop/analysis/compensated_sum.hpp"
#include "fourpop/analysis/energy_budget.hpp"
#include "fourpop/analysis/four_populations.hpp"
#include "fourpop/analysis/friends_of_friends.hpp"
#include "fourpop/analysis/mass_transfer.hpp"
#include "fourpop/analysis/outcome_invariants.hpp"
#include "fourpop/error.hpp"
#include "fourpop/number_text.hpp"

namespace fourpop {
namespace {

struct BodyTotals {
  double mass[2] = {0, 0};
  double filling_factor[2] = {0, 0};  // mass-weighted φ
  std::uint64_t particles[2] = {0, 0};
};

BodyTotals body_totals(const ParticleSet& ps, double matrix_density) {
  if (ps.body.size() != ps.size()) {
    throw InvariantViolation("analysis: the initial state lacks the body id of every particle");
  }
  CompensatedSum mass[2], mass_phi[2];
  BodyTotals totals;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const int b = ps.body[i] == static_cast<std::uint8_t>(BodyId::projectile) ? 1 : 0;
    mass[b] += ps.mass[i];
    mass_phi[b] += ps.mass[i] * ps.density[i] / matrix_density;
    ++totals.particles[b];
  }
  for (int b = 0; b < 2; ++b) {
    totals.mass[b] = mass[b].value();
    totals.filling_factor[b] = totals.mass[b] > 0 ? mass_phi[b].value() / totals.mass[b] : 0;
  }
  return totals;
}

}  // namespace

double linking_length(const ParticleSet& particles, const Numerics& numerics) {
  double h_max = 0;
  for (const double h : particles.smoothing_length) h_max = std::max(h_max, h);
  const double length = numerics.linking_length_factor * h_max;
  if (!(std::isfinite(length) && length > 0)) {
    throw SpecError("numerics.linking_length_factor",
                    "linking length factor · h must be in (0, inf) m; got factor " +
                        number_text(numerics.linking_length_factor, 6) + " and h " +
                        number_text(h_max, 6) + " m");
  }
  return length;
}

std::map<std::string, std::string> analysis_choices(const AnalysisOptions& o) {
  const ClassificationTolerances& t = o.tolerances;
  return {
      {"analysis.fragments",
       "friends-of-friends, linked when |r_i - r_j| <= linking length = "
       "linking_length_factor * max h (h = half the kernel support); linking length " +
           number_text(o.linking_length_m, 6) + " m"},
      {"analysis.frame",
       "velocities and energies of populations and fragments in the centre-of-mass frame of the "
       "initial state (sum m v / sum m at t = 0)"},
      {"analysis.largest_fragment",
       "index 1 is the heaviest fragment even when it is a single particle; index 2 only if it "
       "has >= 2 particles, otherwise it counts as sub-resolution"},
      {"analysis.fragment_order",
       "mass descending; ties: more particles, then smallest particle id"},
      {"analysis.rotational_energy",
       "1/2 L^T I^+ L about the fragment centre of mass; pseudo-inverse dropping inertia "
       "eigenvalues below 1e-12 of the largest (collinear fragments)"},
      {"analysis.population_radius",
       "sphere of volume M / (phi_mean rho_s), phi_mean mass-weighted"},
      {"analysis.power_law_fit",
       "m_cum(m_f) = sum_{m<m_f} m / m_pw at distinct fragment masses; ln m_cum = kappa ln(m_f / "
       "m_max) by least squares through (ln mu_pw, 0) (mu_pw fixed = most massive member / m_pw); "
       "range: m_f >= m_max * 10^-" +
           number_text(o.power_law_fit.fit_decades, 6) +
           ", m_cum > 0; valid when >= " + std::to_string(o.power_law_fit.min_points) + " points"},
      {"analysis.filling_factor_histogram", "power-law mass binned per particle phi, bin width " +
                                                number_text(o.filling_factor_bin_width, 6)},
      {"analysis.mass_transfer", "body ids as the spec names them (not the m_t >= m_p renaming)"},
      {"classification.tolerances",
       "mass_tolerance " + number_text(t.mass_tolerance, 6) + ", max_ejected_particles " +
           std::to_string(t.max_ejected_particles) + ", debris_mass_tolerance " +
           number_text(t.debris_mass_tolerance, 6) + ", erosion_mass_fraction " +
           number_text(t.erosion_mass_fraction, 6) + ", accretion_fraction " +
           number_text(t.accretion_fraction, 6)},
      {"classification.removed_particles", "removed particles count as debris"},
      {"classification.unresolved",
       "a run stopped by its cap before it settled has broad class UNRESOLVED, Guttler type "
       "unspecified; the reason says why it was not settled and what the populations read as"},
      {"classification.f3_broad_class",
       "F3 has m1 > m_t, so its broad class is STICKING (docs/model.md §8 defines broad classes by "
       "m1 "
       "vs m_t)"},
  };
}

Outcome analyse_collision(const SimulationResult& result, const AnalysisOptions& options) {
  const ParticleSet& final_particles = result.particles;
  if (result.initial.size() == 0) {
    throw InvariantViolation("analysis: the simulation result carries no initial state");
  }
  const double rho_s = result.material.matrix_density_kgpm3;
  CompensatedSum initial_mass;
  for (const double m : result.initial.mass) initial_mass += m;

  Outcome o;
  // Frame: centre of mass of the whole system at t = 0 (see header).
  const Vec3 v_cm = centre_of_mass_velocity(result.initial);
  const FragmentLabels labels = find_fragments(final_particles, options.linking_length_m);
  const PopulationAnalysis populations = four_populations(final_particles, labels, v_cm, rho_s);
  o.largest = populations.largest;
  o.second = populations.second;
  o.power_law = populations.power_law;
  o.sub_resolution = populations.sub_resolution;
  o.fragments = fragment_records(populations);

  std::vector<double> pw_masses;
  for (std::size_t k = 0; k < populations.fragments.size(); ++k) {
    if (populations.kind[k] == PopulationKind::power_law) {
      pw_masses.push_back(populations.fragments[k].mass_kg);
    }
  }
  o.power_law_fit = fit_power_law(pw_masses, options.power_law_fit);
  o.power_law_filling_factor = power_law_filling_factor_histogram(
      final_particles, populations, rho_s, options.filling_factor_bin_width);

  o.energy = energy_budget(result.initial, final_particles, result.removed, populations, v_cm);
  CompensatedSum removed_mass;
  for (const double m : result.removed.mass) removed_mass += m;
  o.removed_mass_kg = removed_mass.value();
  o.mass_transfer = mass_transfer(final_particles, populations);

  // The bodies' masses are re-summed here (compensated) rather than taken from result.bodies:
  // a naive sum of N equal masses drifts by up to ~εN/4 relative (6e-12 at the reference
  // geometry's 290k particles), which would trip the 1e-12 mass invariant for no real error.
  // result.bodies is cross-checked instead: its counts exactly, its masses at kBodiesTolerance.
  const BodyTotals before = body_totals(result.initial, rho_s);
  o.initial.target_mass_kg = before.mass[0];
  o.initial.projectile_mass_kg = before.mass[1];
  o.initial.target_particles = before.particles[0];
  o.initial.projectile_particles = before.particles[1];
  const InitialBodies& reported = result.bodies;
  if (reported.target_particles + reported.projectile_particles > 0) {
    // ε N / 4 for N = kMaxParticlesPerRun = 2e7 is 5.5e-10: any naive sum fits under 1e-9.
    constexpr double kBodiesTolerance = 1e-9;
    const bool counts_agree = reported.target_particles == o.initial.target_particles &&
                              reported.projectile_particles == o.initial.projectile_particles;
    const bool masses_agree =
        std::abs(reported.target_mass_kg - o.initial.target_mass_kg) <=
            kBodiesTolerance * o.initial.target_mass_kg &&
        std::abs(reported.projectile_mass_kg - o.initial.projectile_mass_kg) <=
            kBodiesTolerance * o.initial.projectile_mass_kg;
    if (!counts_agree || !masses_agree) {
      throw InvariantViolation(
          "analysis: the simulation's body totals disagree with its initial particle state");
    }
  }
  o.diagnostics = result.diagnostics;
  o.final_particles = final_particles.size();

  ClassificationInput in;
  in.largest = o.largest;
  in.second = o.second;
  in.power_law = o.power_law;
  in.sub_resolution = o.sub_resolution;
  in.removed_mass_kg = o.removed_mass_kg;
  in.removed_particles = result.removed.size();
  in.target_mass_kg = o.initial.target_mass_kg;
  in.projectile_mass_kg = o.initial.projectile_mass_kg;
  in.target_filling_factor = before.filling_factor[0];
  in.projectile_filling_factor = before.filling_factor[1];
  o.classification = classify_outcome(in, options.tolerances);

  // docs/model.md §8: a run whose cap came before it settled has no class yet. Its populations
  // stand; the class they would read as is kept in the reason only. (A result that did not come
  // from the run loop, stop reason unspecified, is classified as it stands.)
  const SettlingResult& settling = result.settling;
  o.settled = settling.settled;
  o.settled_time_s = settling.settled ? settling.settled_time_s : 0;
  o.stop_reason = settling.stop_reason;
  o.not_settled_reason = settling.settled ? NotSettledReason::none : settling.not_settled_reason;
  o.end_time_cap_s = settling.end_time_cap_s;
  if (settling.stop_reason == StopReason::cap_reached && !settling.settled) {
    o.classification.reason = settling.description + "; at the cap the populations read as " +
                              broad_class_name(o.classification.broad) + " (" +
                              guttler_type_name(o.classification.guttler) +
                              "): " + o.classification.reason;
    o.classification.broad = BroadClass::unresolved;
    o.classification.guttler = GuttlerType::unspecified;
    o.classification.transition = false;
  }

  check_outcome_invariants(o, initial_mass.value());
  return o;
}

}  // namespace fourpop
