#include "fourpop/scenario/collision_bodies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "fourpop/material/registered_material_model.hpp"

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
  const double density =
      filling_factor * material.matrix_density_kgpm3;         // docs/model.md §5, ρ = φ ρ_s
  const double mass = density * spacing * spacing * spacing;  // m = φ ρ_s Δx³
  const RunMaterialModel::ParticleHistory history =
      RunMaterialModel::initial_history(filling_factor, material);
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
    particles.sxx[i] = particles.syy[i] = particles.sxy[i] = particles.sxz[i] = particles.syz[i] =
        0.0;
    RunMaterialModel::start_history(particles, i, history);
    particles.body[i] = std::uint8_t(body);
    particles.id[i] = std::uint32_t(i);
  }
}

double closest_approach_offset(const std::vector<Vec3>& target, const std::vector<Vec3>& projectile,
                               double spacing) {
  // Along the collision axis only the leading particle of each lattice column (fixed y, z)
  // matters: the rightmost of the target's, the leftmost of the projectile's.
  auto columns = [spacing](const std::vector<Vec3>& points, bool rightmost) {
    std::map<std::pair<long, long>, Vec3> out;
    for (const Vec3& q : points) {
      const std::pair<long, long> key{std::lround(q[1] / spacing * 2),
                                      std::lround(q[2] / spacing * 2)};
      auto [it, inserted] = out.emplace(key, q);
      if (!inserted && (rightmost ? q[0] > it->second[0] : q[0] < it->second[0])) it->second = q;
    }
    return out;
  };
  const auto leading_target = columns(target, true);
  const auto leading_projectile = columns(projectile, false);
  // A pair with lateral distance ρ < Δx is exactly Δx apart when the projectile is shifted by
  // x_t − x_p + sqrt(Δx² − ρ²); the largest such shift keeps every pair at >= Δx.
  double offset = -std::numeric_limits<double>::infinity();
  for (const auto& [key_t, t] : leading_target)
    for (long dj = -3; dj <= 3; ++dj)
      for (long dk = -3; dk <= 3; ++dk) {
        const auto it = leading_projectile.find({key_t.first + dj, key_t.second + dk});
        if (it == leading_projectile.end()) continue;
        const Vec3& q = it->second;
        const double lateral2 = (t[1] - q[1]) * (t[1] - q[1]) + (t[2] - q[2]) * (t[2] - q[2]);
        if (lateral2 >= spacing * spacing) continue;
        offset = std::max(offset, t[0] - q[0] + std::sqrt(spacing * spacing - lateral2));
      }
  if (std::isfinite(offset)) return offset;
  // No column of one body faces the other (a grazing b): separate the bounding spheres instead.
  auto outermost = [](const std::vector<Vec3>& points, double y0) {
    double r2 = 0;
    for (const Vec3& q : points)
      r2 = std::max(r2, q[0] * q[0] + (q[1] - y0) * (q[1] - y0) + q[2] * q[2]);
    return std::sqrt(r2);
  };
  double y_p = 0;
  for (const Vec3& q : projectile) y_p += q[1] / double(projectile.size());
  const double d = outermost(target, 0) + outermost(projectile, y_p) + spacing;
  return std::sqrt(std::max(d * d - y_p * y_p, 0.0));
}

CollisionBodies make_collision_bodies(const CollisionSpec& spec,
                                      const MaterialParameters& material) {
  const double dx = spec.lattice_spacing_m;
  const double h = spec.numerics.smoothing_length_factor * dx;
  std::vector<Vec3> target = lattice_sphere(spec.target.radius_m, dx, kTargetLatticeOffset);
  std::vector<Vec3> projectile =
      lattice_sphere(spec.projectile.radius_m, dx, kProjectileLatticeOffset);
  const double b = spec.impact_parameter_m;
  for (Vec3& q : projectile) q[1] += b;
  CollisionBodies bodies;
  bodies.target_centre = {0, 0, 0};
  bodies.projectile_centre = {closest_approach_offset(target, projectile, dx), b, 0};
  for (Vec3& q : projectile) q[0] += bodies.projectile_centre[0];
  append_body(bodies.particles, target, bodies.target_centre, {0, 0, 0},
              spec.target.angular_velocity_radps, spec.target.filling_factor, dx, h, BodyId::target,
              material);
  append_body(bodies.particles, projectile, bodies.projectile_centre, {-spec.velocity_mps, 0, 0},
              spec.projectile.angular_velocity_radps, spec.projectile.filling_factor, dx, h,
              BodyId::projectile, material);
  bodies.target_particles = target.size();
  bodies.projectile_particles = projectile.size();
  return bodies;
}

}  // namespace fourpop
