#pragma once
// The head-on restitution and the contact neck over a run (docs/physics.md, restitution and "The
// contact neck"): about 200 samples of e = −(V_p − V_t)·u₀/v0 and of the contact
// (analysis/contact_neck.hpp) over the cap, the end value, and the extremes of the samples.
#include "fourpop/geometry/vec3.hpp"
#include "fourpop/io/state_stream.hpp"
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/run_result.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// e = −(V_p − V_t)·u₀/v0 from the mass-weighted body velocities of both sets together (the kept
// and the removed particles).
double restitution(const ParticleSet& kept, const ParticleSet& removed, const Vec3& approach,
                   double v0);

class RestitutionSampler {
 public:
  // u₀ from the initial state (docs/model.md §5: the collision axis is x); one sample every
  // end/200 of simulated time, the first at t = 0.
  RestitutionSampler(const ParticleSet& initial, const MaterialParameters& material,
                     double velocity_mps, double end_time_s, double support_factor, int threads);

  // After every step: a sample into d.restitution_history and d.contact_history when one is due.
  void observe(double time, const ParticleSet& kept, const ParticleSet& removed,
               SimulationDiagnostics& d);

  // At the end: d.restitution and the extremes of the contact samples, the end state included
  // (d.stored_elastic_energy_j must already hold its stored energy).
  void finish(const ParticleSet& kept, const ParticleSet& removed, SimulationDiagnostics& d) const;

  // For a checkpoint: the next sample's time and the histories it wrote into d so far.
  void save_state(StateWriter& w, const SimulationDiagnostics& d) const;
  void restore_state(StateReader& r, SimulationDiagnostics& d);

 private:
  const MaterialParameters& material_;
  double v0_;
  double support_factor_;
  int threads_;
  Vec3 approach_{0, 0, 0};
  double interval_;
  double next_ = 0;
};

}  // namespace fourpop
