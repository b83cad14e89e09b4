#pragma once
// The run's momentum check: linear and angular momentum at t = 0, and how far the end state (kept
// and removed particles together) has drifted from them, normalised by M v0 and M v0 R.
#include "fourpop/geometry/vec3.hpp"
#include "fourpop/run_result.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

class MomentumClosure {
 public:
  // `centre`: the initial centre of mass, the point the angular momentum is taken about.
  MomentumClosure(const ParticleSet& initial, const Vec3& centre);

  // d.linear_momentum_error = |P_end − P_0| / (M v0) and d.angular_momentum_error =
  // |L_end − L_0| / max(|L_0|, M v0 R), R = r_t + r_p.
  void record(const ParticleSet& kept, const ParticleSet& removed, double velocity_mps,
              double radii_m, SimulationDiagnostics& d) const;

 private:
  Vec3 centre_;
  Vec3 momentum0_;
  Vec3 angular0_;
  double mass_;
};

}  // namespace fourpop
