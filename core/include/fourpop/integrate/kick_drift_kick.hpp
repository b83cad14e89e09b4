#pragma once
// Second-order kick–drift–kick (velocity Verlet) integrator with one rate evaluation per step and
// an adaptive, rejectable step (docs/model.md §4; docs/numerics.md). ρ and S are integrated like v:
//   predicted state  x₁ = x₀ + dt v₀ + dt²/2 a₀,  (v, ρ, S)* = (v, ρ, S)₀ + dt · rate₀
//   rates at the predicted state  → rate*
//   corrected state  (v, ρ, S)₁ = (v, ρ, S)₀ + dt/2 (rate₀ + rate*)
// and both ρ* and ρ₁ are raised to the density floor m W(0, h) where below it
// (sph/density_floor.hpp). The step is rejected (state restored, history untouched) when the limits
// evaluated with rate* allow less than dt / kRejectionRatio; accepted steps commit the porosity
// history.
//
// Tests drive it directly: particles flagged `prescribed` are not integrated (they drift with
// their own velocity and keep ρ, S, p) and `boundary_update` may overwrite their state before
// each rate evaluation (pistons, periodic images).
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "fourpop/integrate/time_step_limits.hpp"
#include "fourpop/io/state_stream.hpp"
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/material/registered_material_model.hpp"
#include "fourpop/neighbour/verlet_lists.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"
#include "fourpop/sph/solid_body_rates.hpp"

namespace fourpop {

// Wall time per phase, summed over the steps (s).
struct PhaseTimes {
  double neighbours_s = 0;        // cell list, neighbour list, spatial re-sort
  double forces_s = 0;            // the two SPH loops (continuity/velocity gradient, momentum)
  double material_s = 0;          // EOS with history, von Mises, stress rates, artificial stress
  double integration_s = 0;       // kicks, drifts, time-step limits, state checks
  std::uint64_t evaluations = 0;  // rate evaluations (accepted + rejected trials)
  std::uint64_t particle_evaluations = 0;
  std::uint64_t interactions = 0;  // neighbour-list entries summed over evaluations
  double total_s() const { return neighbours_s + forces_s + material_s + integration_s; }
};

// Energy moved by each term of the equations, summed over accepted steps, J (docs/physics.md).
// The works are ∫ Σ_i m_i v_i·a_i dt of each part of the momentum equation (trapezoid over each
// step): what it gave to (> 0) or took from (< 0) the kinetic energy.
struct EnergyChannels {
  double stress_work_j = 0;                // σ/ρ² terms
  double artificial_stress_work_j = 0;     // Monaghan (2000) artificial stress
  double viscous_work_j = 0;               // artificial viscosity (≤ 0)
  RunMaterialModel::Dissipation material;  // what the committed EOS and von Mises updates removed
};

struct StepperOptions {
  // Accepted steps between spatial (Morton) re-sorts of the particle set; 0 = never (tests that
  // address particles by index).
  std::uint32_t resort_interval = 25;
  std::vector<std::uint8_t> prescribed;  // per particle, empty = none
  std::function<void(ParticleSet&)> boundary_update;
};

// The per-field tables that drive the integrator's loops (one list, so no loop can forget a
// field): what is saved at the step start and restored on rejection, and the fields integrated
// like v with their rates, by index into the saved list.
inline constexpr std::array<std::vector<double> ParticleSet::*, 13> kSavedFields{
    &ParticleSet::x,   &ParticleSet::y,   &ParticleSet::z,       &ParticleSet::vx,
    &ParticleSet::vy,  &ParticleSet::vz,  &ParticleSet::density, &ParticleSet::pressure,
    &ParticleSet::sxx, &ParticleSet::syy, &ParticleSet::sxy,     &ParticleSet::sxz,
    &ParticleSet::syz};
inline constexpr std::size_t kSavedVelocity = 3, kSavedDensity = 6, kSavedPressure = 7;
inline constexpr std::array<std::vector<double> ParticleSet::*, 3> kPositions{
    &ParticleSet::x, &ParticleSet::y, &ParticleSet::z};

struct IntegratedField {
  std::vector<double> ParticleSet::*state;
  std::vector<double> SphRates::*rate;
  std::size_t saved;  // index in kSavedFields
};
// v (the first three, whose rates also drive the drift), ρ and S.
inline constexpr std::array<IntegratedField, 9> kIntegratedFields{{
    {&ParticleSet::vx, &SphRates::ax, 3},
    {&ParticleSet::vy, &SphRates::ay, 4},
    {&ParticleSet::vz, &SphRates::az, 5},
    {&ParticleSet::density, &SphRates::density_rate, 6},
    {&ParticleSet::sxx, &SphRates::sxx_rate, 8},
    {&ParticleSet::syy, &SphRates::syy_rate, 9},
    {&ParticleSet::sxy, &SphRates::sxy_rate, 10},
    {&ParticleSet::sxz, &SphRates::sxz_rate, 11},
    {&ParticleSet::syz, &SphRates::syz_rate, 12},
}};

class KickDriftKick {
 public:
  // A step is rejected when the limits at the predicted state allow less than dt / this.
  static constexpr double kRejectionRatio = 1.5;
  // The proposed step grows by at most this factor per step.
  static constexpr double kGrowthFactor = 1.25;
  // Below this many particles a step runs on one thread: a dozen parallel regions per step cost
  // more than they gain, and on a busy machine (several jobs) OpenMP's spin-waiting at each
  // barrier dominated small runs completely.
  static constexpr std::size_t kSerialBelow = 6000;

  KickDriftKick(ParticleSet& particles, const MaterialParameters& material,
                const Numerics& numerics, StepperOptions options = {});

  // One accepted step of at most max_dt (s); returns the step taken. Throws SimulationError
  // naming the particle, the quantity and the time when the state turns non-finite or the step
  // falls below numerics.min_time_step_s.
  double step(double max_dt);

  double time() const noexcept { return time_; }
  std::uint64_t steps() const noexcept { return steps_; }
  std::uint64_t rejected_steps() const noexcept { return rejected_; }
  double min_step_taken() const noexcept { return min_dt_; }
  double proposed_time_step() const noexcept { return proposed_dt_; }
  // Accepted steps by what set them (index = TimeStepLimiter), and the sum over accepted steps of
  // the Courant limit alone of the step's end state (s).
  const std::array<std::uint64_t, kTimeStepLimiters>& steps_by_limiter() const noexcept {
    return steps_by_limiter_;
  }
  double courant_limit_sum() const noexcept { return courant_sum_; }
  const EnergyChannels& energy_channels() const noexcept { return channels_; }
  const PhaseTimes& phase_times() const noexcept { return times_; }
  int threads() const noexcept { return threads_; }
  // Threads used for the current particle count.
  int team() const noexcept { return p_.size() < kSerialBelow ? 1 : threads_; }
  // The full Verlet list of the last evaluation: row i holds every j that was within 2h̄ + skin
  // at its last build (test r < 2h̄ for the interacting pairs), and how often it was built.
  const NeighbourList& neighbour_list() const noexcept { return lists_.verlet_list(); }
  // After a step, the rates were evaluated at the current positions, so the Verlet list holds
  // every pair now within 2h̄: that list, or nullptr where a removal or re-sort since has left it
  // holding stale indices.
  const NeighbourList* current_neighbour_list() const noexcept {
    return lists_.valid() ? &lists_.verlet_list() : nullptr;
  }
  std::uint64_t neighbour_list_builds() const noexcept { return lists_.builds(); }
  // Rate evaluations the current Verlet list has served since its build (1 right after one).
  std::uint64_t neighbour_list_uses() const noexcept { return lists_.uses_since_build(); }
  const SphRates& rates() const noexcept { return rates_; }
  const std::vector<std::uint8_t>& prescribed() const noexcept { return options_.prescribed; }

  // Moves the particles farther than `radius` from `centre` out of the set and returns them.
  ParticleSet remove_beyond(const Vec3& centre, double radius);

  // The stepper's whole state between two accepted steps, for a checkpoint (fourpop/io/
  // checkpoint.hpp): the particles, the scalars (time, counts, proposed step, last limit,
  // limiter counts, Courant sum), the energy channels, the phase times, the rates at the step
  // start (those of the last step's PREDICTED state: they cannot be recomputed from the saved
  // state), the material cache and the neighbour lists' state (VerletLists::save_state). The
  // scratch of one step (saved start, trial rates, pair-pass workspace) is not part of it.
  void save_state(StateWriter& w) const;
  // Replaces the state with a saved one, on a stepper built for the same spec (its material
  // update and options come from the spec, not the file); the next step() then takes the same
  // step, bit for bit, as the saved stepper's would have. Throws CheckpointError when the
  // saved state does not fit (counts, sizes); the stepper is then unusable.
  void restore_state(StateReader& r);

 private:
  void evaluate_rates(SphRates& out);
  // The largest displacement since (x0, y0, z0), less the common shift of all particles.
  void resort();
  // Copies the kSavedFields between the particles and saved_: into saved_ when `save` (the
  // step's start), back from it otherwise (a rejected step), on all threads.
  void copy_start(bool save);
  void check_finite(const char* stage) const;
  // docs/model.md §3, "The contact region": every particle with a particle of another body within
  // the kernel support of the pair (the current Verlet list, distances checked) enters it. Only
  // the candidates are scanned: the particles outside the region with a particle of another body
  // in their Verlet row, found again at each build of the list (a pair that is not in the list
  // cannot come within the support before the next build).
  void mark_contact_region();
  // Reorders the particles, their current rates and the prescribed flags together.
  void reorder(const std::vector<std::uint32_t>& order);
  [[noreturn]] void collapse(const TimeStepLimit& limit, double dt) const;

  ParticleSet& p_;
  RunMaterialModel::Update material_;
  RunMaterialModel::Cache material_cache_;
  // mark_contact_region's candidates and the list build they were found on (derived state: a
  // restored stepper finds them again).
  std::vector<std::uint32_t> contact_candidates_;
  std::uint64_t contact_candidates_build_ = std::uint64_t(-1);
  Numerics numerics_;
  SphOptions sph_;
  StepperOptions options_;
  int threads_ = 1;
  double support_factor_ = 2.0;
  double unit_self_weight_ = 0;  // W(0, 1) of the kernel: the density floor (sph/density_floor.hpp)

  VerletLists lists_;  // builds, prunes and keeps the neighbour lists (neighbour/verlet_lists.hpp)
  SphWorkspace work_;
  SphRates rates_;  // at the start of the step
  SphRates trial_;  // at the predicted state
  // The state at the step start, kSavedFields order (restored when a step is rejected).
  std::array<std::vector<double>, 13> saved_;

  double time_ = 0;
  double proposed_dt_ = 0;
  double min_dt_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t rejected_ = 0;
  TimeStepLimit limit_;
  TimeStepLimiter proposed_by_ = TimeStepLimiter::courant;
  std::array<std::uint64_t, kTimeStepLimiters> steps_by_limiter_{};
  double courant_sum_ = 0;
  EnergyChannels channels_;
  PhaseTimes times_;
};

// numerics.threads resolved: 0 = every core of the machine.
int resolve_threads(std::uint32_t requested);

}  // namespace fourpop
