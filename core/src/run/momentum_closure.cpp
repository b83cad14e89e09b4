#include "momentum_closure.hpp"

#include <algorithm>
#include <cmath>

#include "fourpop/sph/conserved_quantities.hpp"

namespace fourpop {
namespace {

double norm(const Vec3& a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}
Vec3 minus(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3 plus(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}

}  // namespace

MomentumClosure::MomentumClosure(const ParticleSet& initial, const Vec3& centre)
    : centre_(centre),
      momentum0_(linear_momentum(initial)),
      angular0_(angular_momentum(initial, centre)),
      mass_(total_mass(initial)) {}

void MomentumClosure::record(const ParticleSet& kept, const ParticleSet& removed,
                             double velocity_mps, double radii_m, SimulationDiagnostics& d) const {
  const Vec3 momentum1 = plus(linear_momentum(kept), linear_momentum(removed));
  const Vec3 angular1 = plus(angular_momentum(kept, centre_), angular_momentum(removed, centre_));
  const double momentum_scale = mass_ * velocity_mps;
  d.linear_momentum_error = norm(minus(momentum1, momentum0_)) / momentum_scale;
  d.angular_momentum_error =
      norm(minus(angular1, angular0_)) / std::max(norm(angular0_), momentum_scale * radii_m);
}

}  // namespace fourpop
