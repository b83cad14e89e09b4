#pragma once
// The head-on restitution and the contact neck over a run (docs/physics.md, restitution and "The
// contact neck"): about 200 samples of e = −(V_p − V_t)·u₀/v0 and of the contact
// (analysis/contact_neck.hpp) over the cap for the histories, the end value, and the extremes
// (peak e, neck p/|T| and σ₁/|T|, stored energy) of finer samples taken at most an eighth of a
// sound crossing apart, so that they do not depend on the cap (docs/physics.md, "The contact
// neck": at 200 samples over a 1.7 s cap a 34 ms ringing was sampled 4 times a period).
#include <cmath>

#include "fourpop/geometry/vec3.hpp"
#include "fourpop/io/state_stream.hpp"
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/neighbour/neighbour_list.hpp"
#include "fourpop/run_result.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// e = −(V_p − V_t)·u₀/v0 from the mass-weighted body velocities of both sets together (the kept
// and the removed particles).
double restitution(const ParticleSet& kept, const ParticleSet& removed, const Vec3& approach,
                   double v0);

class RestitutionSampler {
 public:
  // u₀ from the initial state (docs/model.md §5: the collision axis is x); a history sample
  // every end/200 of simulated time and an extremes sample every min(end/200, crossing/8),
  // crossing_s the sound crossing time the settling window counts in; the first of each at t = 0.
  RestitutionSampler(const ParticleSet& initial, const MaterialParameters& material,
                     double velocity_mps, double end_time_s, double crossing_s,
                     double support_factor, int threads);

  // The extremes sampling interval for a run of this cap and sound crossing time, s.
  static double extremes_interval(double end_time_s, double crossing_s);

  // After every step: an extremes sample when one is due, kept in d.restitution_history and
  // d.contact_history too when a history sample is due. `list`: the integrator's current
  // neighbour list of `kept`, or nullptr (sample_contact, analysis/contact_neck.hpp).
  void observe(double time, const ParticleSet& kept, const ParticleSet& removed,
               SimulationDiagnostics& d, const NeighbourList* list = nullptr);

  // At the end: d.restitution and the extremes of the samples, the end state included
  // (d.stored_elastic_energy_j must already hold its stored energy).
  void finish(const ParticleSet& kept, const ParticleSet& removed, SimulationDiagnostics& d) const;

  // For a checkpoint: the next samples' times, the extremes so far and the histories it wrote
  // into d.
  void save_state(StateWriter& w, const SimulationDiagnostics& d) const;
  void restore_state(StateReader& r, SimulationDiagnostics& d);

 private:
  const MaterialParameters& material_;
  double v0_;
  double support_factor_;
  int threads_;
  Vec3 approach_{0, 0, 0};
  double interval_;
  double extremes_interval_;
  double next_ = 0;
  double next_extremes_ = 0;
  // The extremes of the samples so far (any_neck_: whether a sample had a neck).
  double peak_restitution_ = -INFINITY;
  double peak_stored_j_ = 0;
  bool any_neck_ = false;
  double neck_min_ = 0;
  double neck_max_ = 0;
};

}  // namespace fourpop
