#pragma once
// Synthetic collisions with known answers for the analysis tests: two bodies of lattice particles
// before, and after, a final state assembled by hand from the same particles (fragments as
// compact lattice blobs far apart, single particles, removed particles), so every population's
// mass and count is known exactly.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "fourpop/geometry/vec3.hpp"
#include "fourpop/run_result.hpp"

namespace fourpop::testing {

class SyntheticCollision {
 public:
  // Target: target_particles at filling factor target_phi at rest around the origin; projectile:
  // projectile_particles at projectile_phi moving along +x at projectile_speed. Lattice spacing dx,
  // h = 1.2 dx, so the default linking length 2h links lattice neighbours (and diagonals).
  SyntheticCollision(std::uint32_t target_particles, double target_phi,
                     std::uint32_t projectile_particles, double projectile_phi,
                     double projectile_speed = 1.0, double dx = 0.005)
      : dx_(dx) {
    add_body(target_particles, target_phi, BodyId::target, {0, 0, 0}, {0, 0, 0});
    add_body(projectile_particles, projectile_phi, BodyId::projectile, {-1.0, 0, 0},
             {projectile_speed, 0, 0});
    next_target_ = 0;
    next_projectile_ = target_particles;
    result_.bodies.target_particles = target_particles;
    result_.bodies.projectile_particles = projectile_particles;
    for (std::size_t i = 0; i < result_.initial.size(); ++i) {
      (result_.initial.body[i] == 0 ? result_.bodies.target_mass_kg
                                    : result_.bodies.projectile_mass_kg) += result_.initial.mass[i];
    }
  }

  double dx() const { return dx_; }
  double linking_length() const { return 2.4 * dx_; }
  double particle_mass(BodyId body) const {
    return result_.initial.mass[body == BodyId::target ? 0 : next_projectile_start()];
  }

  // A connected lattice blob of `from_target` + `from_projectile` particles at filling factor phi,
  // every particle moving with `velocity`, at its own place 1 m from every other.
  SyntheticCollision& fragment(std::uint32_t from_target, std::uint32_t from_projectile, double phi,
                               Vec3 velocity = {0, 0, 0}) {
    const std::uint32_t n = from_target + from_projectile;
    const auto side = static_cast<std::uint32_t>(std::ceil(std::cbrt(static_cast<double>(n))));
    const Vec3 centre{static_cast<double>(slot_++), 0, 0};
    for (std::uint32_t k = 0; k < n; ++k) {
      const Vec3 at{centre[0] + dx_ * (k % side), centre[1] + dx_ * ((k / side) % side),
                    centre[2] + dx_ * (k / (side * side))};
      place(k < from_target ? BodyId::target : BodyId::projectile, at, velocity, phi,
            result_.particles);
    }
    return *this;
  }

  // Single particles, each 10 cm from every other (well beyond the linking length).
  SyntheticCollision& singles(std::uint32_t from_target, std::uint32_t from_projectile, double phi,
                              Vec3 velocity = {0, 0, 0}) {
    scatter(from_target, from_projectile, phi, velocity, result_.particles);
    return *this;
  }

  // Particles removed beyond the removal radius.
  SyntheticCollision& removed(std::uint32_t from_target, std::uint32_t from_projectile, double phi,
                              Vec3 velocity = {0, 0, 0}) {
    scatter(from_target, from_projectile, phi, velocity, result_.removed);
    return *this;
  }

  // The result; throws unless every initial particle was used exactly once.
  const SimulationResult& result() const {
    if (next_target_ != next_projectile_start() || next_projectile_ != result_.initial.size()) {
      throw std::logic_error("synthetic collision: not every initial particle was placed");
    }
    return result_;
  }
  SimulationResult& mutable_result() { return result_; }

 private:
  std::uint32_t next_projectile_start() const {
    return static_cast<std::uint32_t>(result_.bodies.target_particles);
  }

  void add_body(std::uint32_t n, double phi, BodyId body, Vec3 corner, Vec3 velocity) {
    const auto side = static_cast<std::uint32_t>(std::ceil(std::cbrt(static_cast<double>(n))));
    ParticleSet& ps = result_.initial;
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::size_t i = ps.size();
      ps.resize(i + 1);
      ps.x[i] = corner[0] + dx_ * (k % side);
      ps.y[i] = corner[1] + dx_ * ((k / side) % side);
      ps.z[i] = corner[2] + dx_ * (k / (side * side));
      ps.vx[i] = velocity[0];
      ps.vy[i] = velocity[1];
      ps.vz[i] = velocity[2];
      ps.mass[i] = phi * result_.material.matrix_density_kgpm3 * dx_ * dx_ * dx_;
      ps.density[i] = phi * result_.material.matrix_density_kgpm3;
      ps.smoothing_length[i] = 1.2 * dx_;
      ps.body[i] = static_cast<std::uint8_t>(body);
      ps.id[i] = static_cast<std::uint32_t>(i);
    }
  }

  void scatter(std::uint32_t from_target, std::uint32_t from_projectile, double phi, Vec3 velocity,
               ParticleSet& into) {
    for (std::uint32_t k = 0; k < from_target + from_projectile; ++k) {
      const Vec3 at{static_cast<double>(slot_), 0.1 * (k % 50), 0.1 * (k / 50)};
      place(k < from_target ? BodyId::target : BodyId::projectile, at, velocity, phi, into);
    }
    ++slot_;
  }

  void place(BodyId body, Vec3 at, Vec3 velocity, double phi, ParticleSet& into) {
    std::uint32_t& next = body == BodyId::target ? next_target_ : next_projectile_;
    const std::uint32_t end = body == BodyId::target
                                  ? next_projectile_start()
                                  : static_cast<std::uint32_t>(result_.initial.size());
    if (next >= end) throw std::logic_error("synthetic collision: body has no particles left");
    into.push_back_from(result_.initial, next++);
    const std::size_t i = into.size() - 1;
    into.x[i] = at[0];
    into.y[i] = at[1];
    into.z[i] = at[2];
    into.vx[i] = velocity[0];
    into.vy[i] = velocity[1];
    into.vz[i] = velocity[2];
    into.density[i] = phi * result_.material.matrix_density_kgpm3;
  }

  double dx_;
  SimulationResult result_;
  std::uint32_t next_target_ = 0, next_projectile_ = 0;
  int slot_ = 3;  // fragments sit at x = 3 m, 4 m, ...: clear of the initial bodies' places
};

}  // namespace fourpop::testing
