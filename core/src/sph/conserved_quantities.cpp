#include "fourpop/sph/conserved_quantities.hpp"

namespace fourpop {

double total_mass(const ParticleSet& p) {
  long double m = 0;
  for (double mi : p.mass) m += mi;
  return double(m);
}

Vec3 centre_of_mass(const ParticleSet& p) {
  long double m = 0, x = 0, y = 0, z = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    m += p.mass[i];
    x += (long double)p.mass[i] * p.x[i];
    y += (long double)p.mass[i] * p.y[i];
    z += (long double)p.mass[i] * p.z[i];
  }
  if (m == 0) return {0, 0, 0};
  return {double(x / m), double(y / m), double(z / m)};
}

Vec3 linear_momentum(const ParticleSet& p) {
  long double x = 0, y = 0, z = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    x += (long double)p.mass[i] * p.vx[i];
    y += (long double)p.mass[i] * p.vy[i];
    z += (long double)p.mass[i] * p.vz[i];
  }
  return {double(x), double(y), double(z)};
}

Vec3 angular_momentum(const ParticleSet& p, const Vec3& about) {
  long double x = 0, y = 0, z = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const long double rx = (long double)p.x[i] - about[0];
    const long double ry = (long double)p.y[i] - about[1];
    const long double rz = (long double)p.z[i] - about[2];
    const long double m = p.mass[i];
    x += m * (ry * p.vz[i] - rz * p.vy[i]);
    y += m * (rz * p.vx[i] - rx * p.vz[i]);
    z += m * (rx * p.vy[i] - ry * p.vx[i]);
  }
  return {double(x), double(y), double(z)};
}

double kinetic_energy(const ParticleSet& p) {
  long double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5L * p.mass[i] *
         ((long double)p.vx[i] * p.vx[i] + (long double)p.vy[i] * p.vy[i] +
          (long double)p.vz[i] * p.vz[i]);
  return double(e);
}

}  // namespace fourpop
