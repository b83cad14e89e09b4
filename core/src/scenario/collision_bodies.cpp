#include "fourpop/scenario/collision_bodies.hpp"

#include <algorithm>
#include <cmath>

#include "fourpop/material/sirono_porosity.hpp"

namespace fourpop {

std::vector<Vec3> lattice_sphere(double radius, double spacing, const Vec3& offset) {
  std::vector<Vec3> points;
  const long n = long(std::ceil(radius / spacing)) + 1;
  const double r2 = radius * radius;
  for (long i = -n; i <= n; ++i)
    for (long j = -n; j <= n; ++j)
      for (long k = -n; k <= n; ++k) {
        const Vec3 p{(double(i) + offset[0]) * spacing, (double(j) + offset[1]) * spacing,
                     (double(k) + offset[2]) * spacing};
        if (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= r2) points.push_back(p);
      }
  return points;
}

void append_body(ParticleSet& particles, const std::vector<Vec3>& points, const Vec3& centre,
                 const Vec3& velocity, const Vec3& angular_velocity, double filling_factor,
                 double spacing, double smoothing_length, BodyId body,
                 const MaterialParameters& material) {
  const std::size_t first = particles.size();
  particles.resize(first + points.size());
  const double density = filling_factor * material.matrix_density_kgpm3;  // MODEL.md §5, ρ = φ ρ_s
  const double mass = density * spacing * spacing * spacing;             // m = φ ρ_s Δx³
  const PorosityHistory history = initial_porosity_history(filling_factor, material);
  const Vec3& w = angular_velocity;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::size_t i = first + k;
    const Vec3 r{points[k][0] - centre[0], points[k][1] - centre[1], points[k][2] - centre[2]};
    particles.x[i] = points[k][0];
    particles.y[i] = points[k][1];
    particles.z[i] = points[k][2];
    // Rigid spin about the body's centre: v = V + ω × r.
    particles.vx[i] = velocity[0] + w[1] * r[2] - w[2] * r[1];
    particles.vy[i] = velocity[1] + w[2] * r[0] - w[0] * r[2];
    particles.vz[i] = velocity[2] + w[0] * r[1] - w[1] * r[0];
    particles.mass[i] = mass;
    particles.density[i] = density;
    particles.smoothing_length[i] = smoothing_length;
    particles.pressure[i] = 0.0;
    particles.sxx[i] = particles.syy[i] = particles.sxy[i] = particles.sxz[i] =
        particles.syz[i] = 0.0;
    particles.reference_filling_factor[i] = history.reference_filling_factor;
    particles.critical_compression[i] = history.critical_compression;
    particles.critical_tension[i] = history.critical_tension;
    particles.body[i] = std::uint8_t(body);
    particles.id[i] = std::uint32_t(i);
  }
}

CollisionBodies make_collision_bodies(const CollisionSpec& spec,
                                      const MaterialParameters& material) {
  const double dx = spec.lattice_spacing_m;
  const double h = spec.numerics.smoothing_length_factor * dx;
  std::vector<Vec3> target = lattice_sphere(spec.target.radius_m, dx, kTargetLatticeOffset);
  std::vector<Vec3> projectile =
      lattice_sphere(spec.projectile.radius_m, dx, kProjectileLatticeOffset);
  auto outermost = [](const std::vector<Vec3>& points) {
    double r2 = 0;
    for (const Vec3& p : points) r2 = std::max(r2, p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::sqrt(r2);
  };
  // Centre distance = outermost layer radii + Δx: by the triangle inequality no pair of
  // particles is closer than Δx, and the pair on the line of centres is Δx apart.
  const double distance = outermost(target) + outermost(projectile) + dx;
  const double b = spec.impact_parameter_m;
  CollisionBodies bodies;
  bodies.target_centre = {0, 0, 0};
  bodies.projectile_centre = {std::sqrt(std::max(distance * distance - b * b, 0.0)), b, 0};
  for (Vec3& p : projectile)
    for (int a = 0; a < 3; ++a) p[std::size_t(a)] += bodies.projectile_centre[std::size_t(a)];
  // If b is so large that the centres are nearly level in x, distance − b² → the projectile
  // sits beside the target; validate_spec keeps b < r_t + r_p.
  append_body(bodies.particles, target, bodies.target_centre, {0, 0, 0},
              spec.target.angular_velocity_radps, spec.target.filling_factor, dx, h,
              BodyId::target, material);
  append_body(bodies.particles, projectile, bodies.projectile_centre, {-spec.velocity_mps, 0, 0},
              spec.projectile.angular_velocity_radps, spec.projectile.filling_factor, dx, h,
              BodyId::projectile, material);
  bodies.target_particles = target.size();
  bodies.projectile_particles = projectile.size();
  return bodies;
}

}  // namespace fourpop
