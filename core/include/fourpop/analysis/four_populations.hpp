#pragma once
// The four populations of docs/model.md §6 (seed §4.2): fragments sorted by mass into the largest
// fragment, the second largest (only if it has more than one SPH particle), the power-law
// population (every other fragment of >= 2 particles) and the sub-resolution population (every
// single-particle fragment). Velocities and energies are in a frame given by the caller: the
// analysis uses the centre-of-mass frame of the whole system (collision_analysis.hpp).
#include <cstdint>
#include <span>
#include <vector>

#include "fourpop/analysis/compensated_sum.hpp"
#include "fourpop/analysis/friends_of_friends.hpp"
#include "fourpop/analysis/outcome.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// Kinematics of one fragment about its own centre of mass.
struct FragmentProperties {
  std::uint32_t label = 0;  // its FragmentLabels number
  std::uint64_t particles = 0;
  double mass_kg = 0;
  double projectile_mass_kg = 0;  // mass of its particles with BodyId::projectile
  Vec3 centre_of_mass_m{0, 0, 0};
  Vec3 velocity_mps{0, 0, 0};      // centre-of-mass velocity in the analysis frame
  double filling_factor_mean = 0;  // mass-weighted φ = ρ/ρ_s
  double filling_factor_min = 0;
  double filling_factor_max = 0;
  double translational_energy_j = 0;  // ½ M V_cm²
  double rotational_energy_j = 0;     // ½ Lᵀ I⁺ L about the centre of mass
  double vibrational_energy_j = 0;    // Σ ½ m |v − V_cm|² − rotational
  // The inertia tensor had a (near-)zero eigenvalue (collinear particles, e.g. every
  // 2-particle fragment) and was inverted on its non-degenerate subspace only.
  bool inertia_singular = false;
  std::uint32_t first_particle_id = 0;  // smallest ParticleSet::id among its members (tie-break)
};

// docs/model.md §6, fragment energies; `frame_velocity_mps` is subtracted from every particle
// velocity.
FragmentProperties fragment_properties(const ParticleSet& particles,
                                       std::span<const std::uint32_t> members,
                                       const Vec3& frame_velocity_mps, double matrix_density_kgpm3);

enum class PopulationKind : std::uint8_t { largest, second, power_law, sub_resolution };

struct PopulationAnalysis {
  Population largest, second, power_law, sub_resolution;
  // Every fragment, heaviest first (ties: more particles first, then smallest first_particle_id).
  std::vector<FragmentProperties> fragments;
  std::vector<PopulationKind> kind;  // kind[k] is the population of fragments[k]
  FragmentMembers members;           // particle indices per FragmentLabels number
};

// Sorts the labelled fragments into the four populations and sums their quantities.
PopulationAnalysis four_populations(const ParticleSet& particles, const FragmentLabels& labels,
                                    const Vec3& frame_velocity_mps, double matrix_density_kgpm3);

// The per-fragment records kept in the outcome: every fragment of >= 2 particles, heaviest first.
std::vector<FragmentRecord> fragment_records(const PopulationAnalysis& populations);

// Mass of the power-law population per filling-factor bin of `bin_width`, binned per particle;
// the first bin's lower edge is the largest multiple of bin_width at or below the smallest φ.
FillingFactorHistogram power_law_filling_factor_histogram(const ParticleSet& particles,
                                                          const PopulationAnalysis& populations,
                                                          double matrix_density_kgpm3,
                                                          double bin_width = 0.01);

}  // namespace fourpop
