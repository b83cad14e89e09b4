#include "fourpop/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "fourpop/analysis/collision_analysis.hpp"
#include "fourpop/error.hpp"
#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/integrate/time_step_limits.hpp"
#include "fourpop/io/snapshot.hpp"
#include "fourpop/kernel/smoothing_kernel.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "fourpop/sph/conserved_quantities.hpp"
#include "fourpop/sph/porosity_stress_update.hpp"

namespace fourpop {
namespace {

using Clock = std::chrono::steady_clock;

double norm(const Vec3& a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}
Vec3 minus(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3 plus(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}

void append(ParticleSet& to, const ParticleSet& from) {
  for (std::size_t i = 0; i < from.size(); ++i) to.push_back_from(from, i);
}

// e = −(V_p − V_t)·u₀/v0 from the mass-weighted body velocities (removed particles included).
double restitution(const ParticleSet& kept, const ParticleSet& removed, const Vec3& approach,
                   double v0) {
  double mass[2] = {0, 0};
  Vec3 momentum[2] = {{0, 0, 0}, {0, 0, 0}};
  for (const ParticleSet* set : {&kept, &removed})
    for (std::size_t i = 0; i < set->size(); ++i) {
      const int b = set->body[i] == std::uint8_t(BodyId::projectile) ? 1 : 0;
      mass[b] += set->mass[i];
      momentum[b][0] += set->mass[i] * set->vx[i];
      momentum[b][1] += set->mass[i] * set->vy[i];
      momentum[b][2] += set->mass[i] * set->vz[i];
    }
  double relative = 0;
  for (int a = 0; a < 3; ++a)
    relative += (momentum[1][a] / mass[1] - momentum[0][a] / mass[0]) * approach[a];
  return -relative / v0;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

std::map<std::string, std::string> numerics_choices(const Numerics& n) {
  return {
      {"kernel", kernel_name(n.kernel)},
      {"smoothing_length", "h = " + number(n.smoothing_length_factor) +
                               " dx, fixed per run; h is HALF the kernel support (support 2h)"},
      {"pair_smoothing_length", "arithmetic mean (h_i + h_j)/2"},
      {"continuity", "integrated dρ/dt = ρ_i Σ_j (m_j/ρ_j)(v_i − v_j)·∇W_ij (no kernel sum)"},
      {"momentum", "antisymmetric σ_i/ρ_i² + σ_j/ρ_j² form"},
      {"artificial_viscosity",
       "Monaghan 1992, approaching pairs, α = " + number(n.viscosity_alpha) +
           ", β = " + number(n.viscosity_beta) + ", η² = 0.01 h², pair-mean c, ρ, h" +
           (n.viscosity_switch == ViscositySwitch::balsara
                ? "; Balsara (1995) switch, pair mean of |∇·v|/(|∇·v| + "
                  "|∇×v| + 1e-4 c/h)"
                : "; no switch")},
      {"viscosity_signal_speed",
       std::string(viscosity_signal_speed_name(n.viscosity_signal_speed)) +
           (n.viscosity_signal_speed == ViscositySignalSpeed::longitudinal
                ? ": c̄ = pair mean of c_l = sqrt((K + 4μ/3)/ρ)"
            : n.viscosity_signal_speed == ViscositySignalSpeed::bulk
                ? ": c̄ = pair mean of sqrt(K/ρ)"
                : ": c̄ = pair mean of sqrt(dΣ/dρ) (at most sqrt(K/ρ)) on the compaction "
                  "branch, sqrt(K/ρ) elsewhere")},
      {"tensile_failure",
       n.tensile_failure == TensileFailureCriterion::none
           ? "none: p = T(φ) however far the dust expands (the paper's model read literally)"
           : std::string(tensile_failure_criterion_name(n.tensile_failure)) +
                 ": dust whose plastic expansion on T(φ) since its last compaction exceeds " +
                 (n.tensile_failure_strain
                      ? "ε_f = " + number(*n.tensile_failure_strain) + " (fixed)"
                      : "ε_f = δ_f/h, δ_f = " + number(n.tensile_failure_opening_m) +
                            " m (crack band)") +
                 (n.tensile_failure == TensileFailureCriterion::principal_stress
                      ? ", or whose largest principal stress −p + λ₁(S) reaches |T(φ)| (Rankine),"
                      : "") +
                 " has failed: p = max(p_el, 0) with φ0′ following φ in tension, S = 0 (Y = "
                 "sqrt(Σ·0)); " +
                 (n.tensile_failure_healing == TensileFailureHealing::compaction
                      ? "any compaction on Σ heals it"
                      : "it heals once compaction on Σ has undone its expansion past ε_f")},
      {"tensile_correction",
       n.tensile_correction ? "Monaghan 2000 artificial stress, ε = " + number(n.tensile_epsilon) +
                                  ", n = " + number(n.tensile_exponent) +
                                  ", W(Δp) at the pair-mean current spacing Δp = (m/ρ)^(1/3), " +
                                  (n.tensile_correction_scope == TensileCorrectionScope::elastic
                                       ? "R = 0 for particles failing in tension (p at T(φ))"
                                       : "on every particle in tension")
                            : "off"},
      {"stress_rate", "Hooke + Jaumann, dS/dt = 2μ(ε̇ − tr ε̇/3) + ΩS − SΩ, Ω = ½(∇v − ∇vᵀ)"},
      {"moduli", "K(φ) and μ(φ) at the particle's current φ = ρ/ρ_s for stress rate and c_l"},
      {"von_mises",
       n.von_mises_rule == VonMisesRule::radial_return
           ? "radial return S → f S, f = min(Y/sqrt(3 J2), 1), J2 = ½ S:S, after every stress "
             "update"
           : "squared factor S → f S, f = min(Y²/(3 J2), 1), J2 = ½ S:S, after every stress "
             "update"},
      {"porosity_eos",
       "update_porosity at φ = ρ/ρ_s; history committed on accepted steps only; "
       "one update lands where small increments along the same path would"},
      {"dense_end",
       "compaction follows Σ up to φ_t where dΣ/dφ = K(φ0′)/φ0′ of the branch through it; beyond, "
       "elastic on that densest branch (across φ_max, unloading elastic); where the implicit φ0′ "
       "reset has no root the current branch is kept"},
      {"phi_above_max", "Σ = ∞ and Y = ∞ for φ >= φ_max (no shear limit); p elastic on its branch"},
      {"integrator",
       "kick-drift-kick, one rate evaluation per step at the predicted state, second order"},
      {"time_step",
       "min of C h/(c_s + 0.6(α c_s + β μ_max)) with c_s = c_l, or max(c_l, sqrt(dΣ/dρ)) on the "
       "compaction branch, C sqrt(h/|a|), δ ρ/|dρ/dt|" +
           std::string(n.max_stress_change > 0
                           ? ", δ_S (sqrt(3 J2(S)) + Y)/sqrt(3 J2(dS/dt)), δ_S = " +
                                 number(n.max_stress_change)
                           : "; no stress-change limit (δ_S = 0)") +
           "; C = " + number(n.courant_factor) + ", δ = " + number(n.max_relative_change)},
      {"step_rejection", "reject and retry when the end-of-step limit < dt/" +
                             number(KickDriftKick::kRejectionRatio) +
                             "; growth <= " + number(KickDriftKick::kGrowthFactor) + " per step"},
      {"min_time_step_s", number(n.min_time_step_s)},
      {"neighbour_search",
       "sparse Morton-sorted cell list, cell = support; full CSR list rebuilt every evaluation "
       "and shared by both loops; particle set re-sorted every 25 steps"},
      {"removal", "particles beyond " + number(n.removal_radius_m) +
                      " m from the initial centre of mass are removed after each step"},
      {"setup",
       "cubic lattices; target lattice offset (dx/2, 0, 0), projectile (dx/2, dx/2, "
       "dx/2) from the centres; outermost layers dx apart on the line of centres"},
      {"threads", std::to_string(resolve_threads(n.threads))},
      {"settling",
       "friends-of-friends check every window/" + std::to_string(n.settling_checks_per_window) +
           " of simulated time; window = " + number(n.settling_window_crossings) +
           " longitudinal sound crossings of the larger body's diameter at its initial phi; "
           "settled when every check over the window is calm (body-wise speed across each "
           "contact and closing speed of separate fragments on a meeting course <= " +
           number(n.settling_speed_tolerance) +
           " v0, among fragments and body parts of >= max(4, 1% of the smaller body) "
           "particles) and each population's mass stays within " +
           number(n.settling_mass_tolerance) +
           " of the total mass of the last check (largest/second present alike; power-law and "
           "sub-resolution counts within max(2, 5%)); no verdict before one window"},
      {"end_time",
       "a cap: the run ends at the first settled check or at end_time_s; unset end_time_s = "
       "4 (r_t + r_p)/v0 + 20 sound crossings of the larger body, clamped to [1e-4, 100] s"},
  };
}

SimulationResult simulate(const CollisionSpec& spec, const ProgressCallback& progress,
                          std::stop_token stop) {
  validate_spec(spec);
  const auto wall_start = Clock::now();
  MaterialParameters material = material_preset(spec.material.preset);
  apply_material_overrides(material, spec.material.overrides);

  SimulationResult result;
  result.material = material;
  {
    CollisionBodies bodies = make_collision_bodies(spec, material);
    result.bodies.target_particles = bodies.target_particles;
    result.bodies.projectile_particles = bodies.projectile_particles;
    for (std::size_t i = 0; i < bodies.particles.size(); ++i)
      (bodies.particles.body[i] == std::uint8_t(BodyId::target)
           ? result.bodies.target_mass_kg
           : result.bodies.projectile_mass_kg) += bodies.particles.mass[i];
    result.initial = bodies.particles;
    result.particles = std::move(bodies.particles);
  }
  const Vec3 centre = centre_of_mass(result.initial);
  const Vec3 momentum0 = linear_momentum(result.initial);
  const Vec3 angular0 = angular_momentum(result.initial, centre);
  const double mass = total_mass(result.initial);
  const double end = end_time_cap_s(spec, material);
  SettlingResult& settling = result.settling;
  settling.end_time_cap_s = end;
  settling.automatic_cap = !spec.end_time_s.has_value();
  settling.criteria = settling_criteria(
      spec, material, std::min(result.bodies.target_particles, result.bodies.projectile_particles),
      linking_length(result.initial, spec.numerics));
  SettlingDetector detector(settling.criteria);
  const double check_interval = settling.criteria.check_interval_s;
  double next_check = check_interval;
  std::string settling_text = "contact";
  double settling_wall = 0;

  KickDriftKick stepper(result.particles, material, spec.numerics);
  const double support_factor = SmoothingKernel(spec.numerics.kernel).support_factor();
  const int threads = stepper.threads();
  const double stored0 = stored_elastic_energy(result.initial, material);
  // The initial approach direction of V_p − V_t, for the restitution.
  Vec3 approach{0, 0, 0};
  {
    const double e0 = restitution(result.initial, {}, {1, 0, 0}, 1.0);  // = −(V_p − V_t)·x̂
    approach = {e0 > 0 ? -1.0 : 1.0, 0, 0};  // docs/model.md §5: the collision axis is x
  }
  // About 200 restitution samples over the run.
  const double restitution_interval = end / 200;
  double next_restitution = 0;

  // Snapshots k = 0 .. count−1 at t_k = end·k/(count−1) (one snapshot: at the end).
  const std::uint32_t snapshots = spec.snapshots.count;
  std::uint32_t next_snapshot = 0;
  auto snapshot_time = [&](std::uint32_t k) {
    return snapshots <= 1 ? end : end * double(k) / double(snapshots - 1);
  };
  auto write_due_snapshots = [&](bool final_state) {
    while (next_snapshot < snapshots &&
           (final_state || stepper.time() >= snapshot_time(next_snapshot) * (1 - 1e-12))) {
      write_snapshot(spec.snapshots.directory, next_snapshot, stepper.time(), result.particles,
                     material);
      ++next_snapshot;
    }
  };
  write_due_snapshots(false);

  const auto loop_start = Clock::now();
  auto last_report = loop_start;
  double last_report_time = 0;
  double recent_rate = 0;  // simulated s per wall s
  std::uint64_t particle_steps = 0;
  double neighbour_sum = 0;
  auto report = [&](Clock::time_point now) {
    if (!progress) return;
    const double wall = std::chrono::duration<double>(now - last_report).count();
    if (wall > 0 && stepper.time() > last_report_time)
      recent_rate = (stepper.time() - last_report_time) / wall;
    SimulationProgress p;
    p.simulated_time_s = stepper.time();
    p.end_time_s = end;
    p.step = stepper.steps();
    p.particles = result.particles.size();
    p.eta_s = recent_rate > 0 ? (end - stepper.time()) / recent_rate : 0;
    p.settling = settling_text;
    progress(p);
    last_report = now;
    last_report_time = stepper.time();
  };
  report(loop_start);

  while (stepper.time() < end * (1 - 1e-12)) {
    if (stop.stop_requested()) throw Cancelled();
    double max_dt = end - stepper.time();
    if (next_snapshot < snapshots)
      max_dt = std::min(max_dt, std::max(snapshot_time(next_snapshot) - stepper.time(), 0.0));
    if (!(max_dt > 0)) max_dt = end - stepper.time();
    particle_steps += result.particles.size();
    neighbour_sum +=
        result.particles.size() == 0
            ? 0.0
            : double(stepper.neighbour_list().interactions()) / double(result.particles.size());
    stepper.step(max_dt);
    ParticleSet gone = stepper.remove_beyond(centre, spec.numerics.removal_radius_m);
    if (gone.size()) append(result.removed, gone);
    write_due_snapshots(false);
    if (stepper.time() >= next_restitution) {
      result.diagnostics.restitution_history.emplace_back(
          stepper.time(),
          restitution(result.particles, result.removed, approach, spec.velocity_mps));
      result.diagnostics.contact_history.push_back(
          sample_contact(result.particles, material, support_factor, stepper.time(), threads));
      next_restitution = stepper.time() + restitution_interval;
    }
    if (stepper.time() >= next_check * (1 - 1e-12)) {
      const auto check_start = Clock::now();
      const SettlingVerdict& verdict =
          detector.add(settling_check(result.particles, stepper.time(), settling.criteria));
      settling_wall += std::chrono::duration<double>(Clock::now() - check_start).count();
      while (next_check <= stepper.time() * (1 + 1e-12)) next_check += check_interval;
      settling_text = settling_progress_text(verdict, settling.criteria);
      if (verdict.settled()) {
        settling.settled = true;
        settling.settled_time_s = verdict.time_s;
        break;
      }
    }
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_report).count() >= 0.5) report(now);
  }
  settling.stop_reason = settling.settled ? StopReason::settled : StopReason::cap_reached;
  if (!settling.settled) {
    // The cap came first: judge the final state too, unless a check has just done so.
    if (detector.history().empty() || detector.history().back().time_s < stepper.time()) {
      const auto check_start = Clock::now();
      detector.add(settling_check(result.particles, stepper.time(), settling.criteria));
      settling_wall += std::chrono::duration<double>(Clock::now() - check_start).count();
    }
    const SettlingVerdict& verdict = detector.verdict();
    // A final check may find the window complete exactly at the cap: that is settled too.
    if (verdict.settled()) {
      settling.settled = true;
      settling.settled_time_s = verdict.time_s;
      settling.stop_reason = StopReason::settled;
    } else {
      settling.not_settled_reason = verdict.reason;
      settling.description =
          not_settled_description(verdict, detector.history().back(), settling.criteria);
    }
    settling_text = settling_progress_text(verdict, settling.criteria);
  }
  if (settling.settled) {
    std::ostringstream text;
    text << "settled at " << settling.settled_time_s * 1e3 << " ms: calm and unchanged over the "
         << settling.criteria.window_s * 1e3 << " ms window";
    settling.description = text.str();
  }
  write_due_snapshots(true);
  const double loop_wall = std::chrono::duration<double>(Clock::now() - loop_start).count();
  report(Clock::now());

  SimulationDiagnostics& d = result.diagnostics;
  d.steps = stepper.steps();
  d.rejected_steps = stepper.rejected_steps();
  d.simulated_time_s = stepper.time();
  d.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  d.removed_particles = result.removed.size();
  const Vec3 momentum1 = plus(linear_momentum(result.particles), linear_momentum(result.removed));
  const Vec3 angular1 =
      plus(angular_momentum(result.particles, centre), angular_momentum(result.removed, centre));
  const double momentum_scale = mass * spec.velocity_mps;
  d.linear_momentum_error = norm(minus(momentum1, momentum0)) / momentum_scale;
  d.angular_momentum_error =
      norm(minus(angular1, angular0)) /
      std::max(norm(angular0), momentum_scale * (spec.target.radius_m + spec.projectile.radius_m));
  d.min_time_step_s = stepper.min_step_taken();
  d.particle_steps_per_s = loop_wall > 0 ? double(particle_steps) / loop_wall : 0;
  d.threads = std::uint32_t(stepper.threads());
  const PhaseTimes& t = stepper.phase_times();
  d.neighbour_time_s = t.neighbours_s;
  d.force_time_s = t.forces_s;
  d.material_time_s = t.material_s;
  d.integration_time_s = t.integration_s;
  d.mean_neighbours = d.steps ? neighbour_sum / double(d.steps) : 0;
  const EnergyChannels& channels = stepper.energy_channels();
  d.viscous_dissipation_j = -channels.viscous_work_j;
  d.compaction_dissipation_j = channels.material.compaction_j;
  d.expansion_dissipation_j = channels.material.expansion_j;
  d.von_mises_dissipation_j = channels.material.von_mises_j;
  d.elastic_residual_j = channels.material.elastic_residual_j;
  d.artificial_stress_work_j = channels.artificial_stress_work_j;
  d.stored_elastic_energy_j = stored_elastic_energy(result.particles, material) +
                              stored_elastic_energy(result.removed, material);
  const double material_channels = d.stored_elastic_energy_j - stored0 +
                                   d.compaction_dissipation_j + d.expansion_dissipation_j +
                                   d.von_mises_dissipation_j + d.elastic_residual_j;
  d.stress_work_residual_j = -channels.stress_work_j - material_channels;
  const double kinetic0 = kinetic_energy(result.initial);
  const double kinetic1 = kinetic_energy(result.particles) + kinetic_energy(result.removed);
  d.energy_budget_error_j =
      kinetic0 - kinetic1 -
      (d.viscous_dissipation_j - d.artificial_stress_work_j - channels.stress_work_j);
  d.restitution = restitution(result.particles, result.removed, approach, spec.velocity_mps);
  // The extremes of the contact samples, the end state included (its stored energy is d's).
  // Without any sample that had a neck, both neck extremes stay 0.
  d.peak_stored_elastic_energy_j = d.stored_elastic_energy_j;
  bool any_neck = false;
  for (const ContactSample& c : d.contact_history) {
    d.peak_stored_elastic_energy_j =
        std::max(d.peak_stored_elastic_energy_j, c.stored_elastic_energy_j);
    if (!c.neck_particles) continue;
    d.neck_min_pressure_over_tensile_strength =
        any_neck ? std::min(d.neck_min_pressure_over_tensile_strength,
                            c.min_pressure_over_tensile_strength)
                 : c.min_pressure_over_tensile_strength;
    d.neck_max_tension_over_tensile_strength =
        any_neck ? std::max(d.neck_max_tension_over_tensile_strength,
                            c.max_tension_over_tensile_strength)
                 : c.max_tension_over_tensile_strength;
    any_neck = true;
  }
  d.mean_time_step_s = d.steps ? d.simulated_time_s / double(d.steps) : 0;
  d.mean_courant_time_step_s = d.steps ? stepper.courant_limit_sum() / double(d.steps) : 0;
  for (std::size_t k = 0; k < kTimeStepLimiters; ++k)
    if (const std::uint64_t count = stepper.steps_by_limiter()[k])
      d.steps_by_limiter[limiter_name(TimeStepLimiter(k))] = count;
  d.settling_checks = detector.history().size();
  d.settling_time_s = settling_wall;
  d.settling_check_interval_s = check_interval;
  d.settling_window_s = settling.criteria.window_s;
  return result;
}

}  // namespace fourpop
