#pragma once
// Initial conditions of a collision (docs/model.md §5): two lattice spheres.
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// Lattice points inside a sphere: centre + (offset + (i, j, k))·Δx for integers i, j, k, kept when
// their distance from the centre is <= radius. `offset` is in units of Δx.
std::vector<Vec3> lattice_sphere(double radius, double spacing, const Vec3& offset);

// Where the lattice of each body sits relative to its centre, in units of Δx. The projectile's
// lattice is the target's shifted by Δx/2 in y and z (docs/model.md §5). The x offset of 1/2 for
// both (body centres in the middle of a lattice cell) is the alignment that reproduces all three of
// the paper's particle counts within 0.1 % (238,238 / 51,477 / 1,905 at Δx = 2.6 mm); centring a
// lattice point misses the 2 cm count by 1.6 %.
inline constexpr Vec3 kTargetLatticeOffset{0.5, 0.0, 0.0};
inline constexpr Vec3 kProjectileLatticeOffset{0.5, 0.5, 0.5};

struct CollisionBodies {
  ParticleSet particles;  // target first, then projectile; id = index
  Vec3 target_centre{0, 0, 0};
  Vec3 projectile_centre{0, 0, 0};
  std::size_t target_particles = 0;
  std::size_t projectile_particles = 0;
};

// The x shift of the projectile's particles (given relative to its centre, impact parameter
// already applied in y) that makes the closest target–projectile pair exactly `spacing` apart,
// all others farther: "one lattice spacing apart at the closest point" (docs/model.md §5).
double closest_approach_offset(const std::vector<Vec3>& target, const std::vector<Vec3>& projectile,
                               double spacing);

// docs/model.md §5: target at rest at the origin; projectile at (d_x, b, 0) moving with −v0 along
// x, d_x = closest_approach_offset (no particle pair starts closer than Δx, the closest exactly Δx
// apart); spin v += ω × (r − centre); m = φ ρ_s Δx³, ρ = φ ρ_s, h = smoothing_length_factor·Δx (h =
// half the kernel support), p = 0, S = 0, porosity history of the body's φ.
CollisionBodies make_collision_bodies(const CollisionSpec& spec,
                                      const MaterialParameters& material);

// Appends one body to `particles` (used by the collision set-up and by tests that need a single
// sphere): lattice points `points` (absolute positions) around `centre`, moving with `velocity`
// plus spin.
void append_body(ParticleSet& particles, const std::vector<Vec3>& points, const Vec3& centre,
                 const Vec3& velocity, const Vec3& angular_velocity, double filling_factor,
                 double spacing, double smoothing_length, BodyId body,
                 const MaterialParameters& material);

}  // namespace fourpop
