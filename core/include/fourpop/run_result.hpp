#pragma once
// What one run reports while it goes (SimulationProgress) and what it returns (SimulationResult:
// the states, the diagnostics, how it stopped), as plain records. They sit below analysis/: the
// analysis reads them (analysis/outcome.hpp, analysis/collision_analysis.hpp) and the run loop's
// owners fill them (core/src/run/, docs/design.md §3), so neither includes the other's header.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "fourpop/material/material_parameters.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

struct SimulationProgress {
  double simulated_time_s = 0;
  double end_time_s = 0;
  std::uint64_t step = 0;
  std::uint64_t particles = 0;
  double eta_s = 0;      // wall time left to the cap, estimated from the recent rate
  std::string settling;  // settling state of the last check: "contact", "settling 12/20 ms", ...
};

// Called at least once a second of wall time, from the simulating thread.
using ProgressCallback = std::function<void(const SimulationProgress&)>;

// One sample of the contact between the bodies (analysis/contact_neck.hpp, sample_contact).
struct ContactSample {
  double time_s = 0;
  // Particles with a particle of the other body within the kernel support 2h̄: the neck.
  std::uint64_t neck_particles = 0;
  // Over the neck: min p/|T(φ)| (−1: on the tensile yield curve, failing) and max σ₁/|T(φ)|,
  // σ₁ the largest principal stress of σ = −p I + S (> 0: tension; above 1, the neck pulls
  // harder than the dust's tensile strength). Both 0 without a neck.
  double min_pressure_over_tensile_strength = 0;
  double max_tension_over_tensile_strength = 0;
  double stored_elastic_energy_j = 0;  // in all particles (volumetric + shear), J
};

struct SimulationDiagnostics {
  std::uint64_t steps = 0;
  std::uint64_t rejected_steps = 0;
  double simulated_time_s = 0;
  double wall_time_s = 0;
  std::uint64_t removed_particles = 0;
  double linear_momentum_error = 0;   // |P_end − P_0| / (M v0)
  double angular_momentum_error = 0;  // |L_end − L_0| / max(|L_0|, M v0 R)
  double min_time_step_s = 0;
  double particle_steps_per_s = 0;
  std::uint32_t threads = 1;
  // Added by the SPH core: wall time per phase of the stepper (s) and the mean neighbour count.
  double neighbour_time_s = 0;    // cell list, neighbour list, spatial re-sort
  double force_time_s = 0;        // the two SPH pair loops
  double material_time_s = 0;     // EOS with history, von Mises, stress rates
  double integration_time_s = 0;  // kicks, drifts, time-step limits, state checks
  // Half Verlet list entries per particle (each pair once, skin pairs included: ~0.7 × the
  // neighbours within 2h̄), averaged over steps.
  double mean_neighbours = 0;
  // What holds the run back (docs/numerics.md, time integration).
  double mean_time_step_s = 0;          // simulated time / accepted steps
  double mean_courant_time_step_s = 0;  // mean of the Courant limit alone over accepted steps
  std::map<std::string, std::uint64_t> steps_by_limiter;  // limiter_name -> accepted steps
  // Where the energy went (docs/physics.md, energy channels), J. The budget
  //   kinetic₀ = kinetic_end + viscous + stored_end − stored₀ + compaction + expansion
  //              + von_mises + elastic_residual + stress_work_residual − artificial_stress_work
  //              + budget_error
  // closes by definition; budget_error is the time-integration error of the kinetic energy
  // (kinetic₀ − kinetic_end against the works of the momentum terms) and stress_work_residual
  // the part of the stress forces' work that the particles' own material updates do not see.
  double viscous_dissipation_j = 0;     // removed by the artificial viscosity
  double compaction_dissipation_j = 0;  // plastic compaction (updates on Σ)
  double expansion_dissipation_j = 0;   // plastic expansion in tension (updates on T)
  double von_mises_dissipation_j = 0;   // shear energy removed by the von Mises limit
  double elastic_residual_j = 0;        // volumetric work not stored on elastic updates
  double artificial_stress_work_j = 0;  // work of the artificial stress on the kinetic energy
  double stored_elastic_energy_j = 0;   // at the end (volumetric + shear)
  double stress_work_residual_j = 0;
  double energy_budget_error_j = 0;
  // Head-on restitution from the body ids: e = −(V_p − V_t)·u₀ / v0, u₀ the initial direction of
  // V_p − V_t; −1 at the start, > 0 once the bodies' centres of mass recede.
  double restitution = 0;       // at the end
  double peak_restitution = 0;  // the largest e of the extremes samples and the end
  std::vector<std::pair<double, double>> restitution_history;  // (t in s, e), in time order
  // The contact neck and the stored elastic energy (analysis/contact_neck.hpp), sampled with the
  // restitution, and their extremes over the finer extremes samples (run/restitution_sampler.hpp:
  // at most an eighth of a sound crossing apart) and the end state: the lowest p/|T(φ)| and the
  // highest σ₁/|T(φ)| at the neck, and the most elastic energy stored at once.
  std::vector<ContactSample> contact_history;
  double neck_min_pressure_over_tensile_strength = 0;
  double neck_max_tension_over_tensile_strength = 0;
  double peak_stored_elastic_energy_j = 0;
  // Settling detection (analysis/settling.hpp).
  std::uint64_t settling_checks = 0;
  double settling_time_s = 0;            // wall time spent in settling checks, s
  double settling_check_interval_s = 0;  // simulated time between checks, s
  double settling_window_s = 0;          // s
};

// The settling criteria of a run (analysis/settling.hpp, settling_criteria).
struct SettlingCriteria {
  double check_interval_s = 0;     // simulated time between checks, s
  double window_s = 0;             // calm and unchanged over this long before "settled", s
  double minimum_time_s = 0;       // no settled verdict before this simulated time, s
  double mass_tolerance = 0.01;    // |Δm| of each population over the window / total mass, 1
  double count_tolerance = 0.05;   // relative change of a population's fragment count, 1
  std::uint64_t count_floor = 2;   // ... with this absolute allowance, count
  double speed_tolerance_mps = 0;  // body-wise speed across a contact, closing speed, m/s
  std::uint64_t resolution_particles = 2;  // fragments and body parts below this are ignored
  double linking_length_m = 0;             // friends-of-friends linking length, m
};

// Why a run is not settled at a check (kept when the cap comes first).
enum class NotSettledReason : std::uint8_t {
  none,
  in_contact_receding,    // still in contact but receding
  in_contact_compacting,  // still in contact and approaching
  fragments_approaching,  // separate fragments still closing on each other
  partition_changing,     // the populations changed within the window
  window_incomplete,      // calm and unchanged, but for less than the window
};

enum class StopReason : std::uint8_t { unspecified, settled, cap_reached, cancelled };

// How the run ended and why it was or was not settled.
struct SettlingResult {
  bool settled = false;
  double settled_time_s = 0;  // simulated time of the first settled check, s (0 when not)
  StopReason stop_reason = StopReason::unspecified;
  NotSettledReason not_settled_reason = NotSettledReason::none;
  std::string description;    // the last verdict in words
  double end_time_cap_s = 0;  // the cap the run had (spec value or automatic), s
  bool automatic_cap = false;
  SettlingCriteria criteria;
};

// What the analysis needs to know of the bodies before the collision.
struct InitialBodies {
  double target_mass_kg = 0;
  double projectile_mass_kg = 0;
  std::uint64_t target_particles = 0;
  std::uint64_t projectile_particles = 0;
};

struct SimulationResult {
  ParticleSet initial;    // the state at t = 0 (for the initial energy and momentum)
  ParticleSet particles;  // the state at the end time, removed particles excluded
  ParticleSet removed;    // removed particles, as they were when removed
  InitialBodies bodies;
  MaterialParameters material;  // resolved preset + overrides
  SimulationDiagnostics diagnostics;
  SettlingResult settling;
};

}  // namespace fourpop
