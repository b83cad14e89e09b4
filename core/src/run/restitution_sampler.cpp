#include "restitution_sampler.hpp"

#include <algorithm>
#include <cstdint>

#include "fourpop/analysis/contact_neck.hpp"

namespace fourpop {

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

RestitutionSampler::RestitutionSampler(const ParticleSet& initial,
                                       const MaterialParameters& material, double velocity_mps,
                                       double end_time_s, double crossing_s, double support_factor,
                                       int threads)
    : material_(material),
      v0_(velocity_mps),
      support_factor_(support_factor),
      threads_(threads),
      interval_(end_time_s / 200),
      extremes_interval_(extremes_interval(end_time_s, crossing_s)) {
  const double e0 = restitution(initial, {}, {1, 0, 0}, 1.0);  // = −(V_p − V_t)·x̂
  approach_ = {e0 > 0 ? -1.0 : 1.0, 0, 0};                     // docs/model.md §5: axis x
}

double RestitutionSampler::extremes_interval(double end_time_s, double crossing_s) {
  // A sinusoid of period P sampled Δt apart is read at least cos(π Δt/P) of its amplitude: with
  // Δt = crossing/8 the slow contact's ringing (P ≈ 3 crossings) is read within 1 %.
  return crossing_s > 0 ? std::min(end_time_s / 200, crossing_s / 8) : end_time_s / 200;
}

void RestitutionSampler::observe(double time, const ParticleSet& kept, const ParticleSet& removed,
                                 SimulationDiagnostics& d, const NeighbourList* list) {
  if (time < next_extremes_ && time < next_) return;
  const double e = restitution(kept, removed, approach_, v0_);
  const ContactSample c = sample_contact(kept, material_, support_factor_, time, threads_, list);
  peak_restitution_ = std::max(peak_restitution_, e);
  peak_stored_j_ = std::max(peak_stored_j_, c.stored_elastic_energy_j);
  if (c.neck_particles) {
    neck_min_ = any_neck_ ? std::min(neck_min_, c.min_pressure_over_tensile_strength)
                          : c.min_pressure_over_tensile_strength;
    neck_max_ = any_neck_ ? std::max(neck_max_, c.max_tension_over_tensile_strength)
                          : c.max_tension_over_tensile_strength;
    any_neck_ = true;
  }
  next_extremes_ = time + extremes_interval_;
  if (time < next_) return;
  d.restitution_history.emplace_back(time, e);
  d.contact_history.push_back(c);
  next_ = time + interval_;
}

void RestitutionSampler::finish(const ParticleSet& kept, const ParticleSet& removed,
                                SimulationDiagnostics& d) const {
  d.restitution = restitution(kept, removed, approach_, v0_);
  d.peak_restitution = std::max(peak_restitution_, d.restitution);
  d.peak_stored_elastic_energy_j = std::max(peak_stored_j_, d.stored_elastic_energy_j);
  // Without any sample that had a neck, both neck extremes stay 0.
  d.neck_min_pressure_over_tensile_strength = any_neck_ ? neck_min_ : 0;
  d.neck_max_tension_over_tensile_strength = any_neck_ ? neck_max_ : 0;
}

void RestitutionSampler::save_state(StateWriter& w, const SimulationDiagnostics& d) const {
  w.tag("RSTS");
  w.f64(next_);
  w.f64(next_extremes_);
  w.f64(peak_restitution_);
  w.f64(peak_stored_j_);
  w.u64(any_neck_ ? 1 : 0);
  w.f64(neck_min_);
  w.f64(neck_max_);
  w.u64(d.restitution_history.size());
  for (const auto& [time, e] : d.restitution_history) {
    w.f64(time);
    w.f64(e);
  }
  w.u64(d.contact_history.size());
  for (const ContactSample& c : d.contact_history) {
    w.f64(c.time_s);
    w.u64(c.neck_particles);
    w.f64(c.min_pressure_over_tensile_strength);
    w.f64(c.max_tension_over_tensile_strength);
    w.f64(c.stored_elastic_energy_j);
  }
}

void RestitutionSampler::restore_state(StateReader& r, SimulationDiagnostics& d) {
  r.expect_tag("RSTS");
  next_ = r.f64();
  next_extremes_ = r.f64();
  peak_restitution_ = r.f64();
  peak_stored_j_ = r.f64();
  any_neck_ = r.u64() != 0;
  neck_min_ = r.f64();
  neck_max_ = r.f64();
  const std::uint64_t samples = r.u64();
  if (samples > r.remaining() / 16) throw CheckpointError("the restitution history is cut short");
  d.restitution_history.clear();
  for (std::uint64_t k = 0; k < samples; ++k) {
    const double time = r.f64();
    d.restitution_history.emplace_back(time, r.f64());
  }
  const std::uint64_t contacts = r.u64();
  if (contacts > r.remaining() / 40) throw CheckpointError("the contact history is cut short");
  d.contact_history.clear();
  for (std::uint64_t k = 0; k < contacts; ++k) {
    ContactSample c;
    c.time_s = r.f64();
    c.neck_particles = r.u64();
    c.min_pressure_over_tensile_strength = r.f64();
    c.max_tension_over_tensile_strength = r.f64();
    c.stored_elastic_energy_j = r.f64();
    d.contact_history.push_back(c);
  }
}

}  // namespace fourpop
