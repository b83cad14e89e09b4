#pragma once
// Particle state as structure-of-arrays (docs/design.md §7): one contiguous array per quantity so
// the hot loops stream and vectorise. The set is kept in spatial (Morton) order; `id` remembers
// each particle's index at creation. The material model's per-particle history is the model's
// own structure-of-arrays (fourpop/material/material_history.hpp), held here as `history` so that
// every whole-state operation carries it (docs/design.md §7, "The material seam").
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fourpop/material/registered_material_history.hpp"
#include "fourpop/sph/tensor.hpp"

namespace fourpop {

enum class BodyId : std::uint8_t { target = 0, projectile = 1 };

struct ParticleSet {
  // Position (m) and velocity (m/s).
  std::vector<double> x, y, z;
  std::vector<double> vx, vy, vz;
  std::vector<double> mass;              // kg
  std::vector<double> density;           // ρ, kg/m³; filling factor φ = ρ/ρ_s
  std::vector<double> smoothing_length;  // h (half the kernel support), m
  std::vector<double> pressure;          // p, Pa
  // Deviatoric stress S (symmetric, traceless: S_zz = −S_xx − S_yy), Pa.
  std::vector<double> sxx, syy, sxy, sxz, syz;
  // The run's material history (fourpop/material/registered_material_history.hpp), one array
  // per quantity like the arrays above.
  RunMaterialHistory history;
  std::vector<std::uint8_t> body;  // BodyId of the body the particle came from
  std::vector<std::uint32_t> id;   // index at creation

  std::size_t size() const noexcept { return x.size(); }
  void resize(std::size_t n);
  // Appends particle i of `other`.
  void push_back_from(const ParticleSet& other, std::size_t i);
  // Reorders every array by `order` (new position k holds old particle order[k]).
  void permute(const std::vector<std::uint32_t>& order);
  // Particle i's deviatoric stress as a tensor.
  SymmetricTensor3 deviator(std::size_t i) const noexcept {
    return SymmetricTensor3::deviator(sxx[i], syy[i], sxy[i], sxz[i], syz[i]);
  }
};

// Every per-particle array of real numbers of the set itself (the material history lists its own:
// RunMaterialHistory::arrays()), so whole-state operations are written once and cannot forget a
// field.
inline constexpr std::array<std::vector<double> ParticleSet::*, 15> kParticleRealArrays{
    &ParticleSet::x,        &ParticleSet::y,       &ParticleSet::z,
    &ParticleSet::vx,       &ParticleSet::vy,      &ParticleSet::vz,
    &ParticleSet::mass,     &ParticleSet::density, &ParticleSet::smoothing_length,
    &ParticleSet::pressure, &ParticleSet::sxx,     &ParticleSet::syy,
    &ParticleSet::sxy,      &ParticleSet::sxz,     &ParticleSet::syz};

// The number of real arrays per particle: the set's and the material history's.
inline constexpr std::size_t kParticleRealArrayCount =
    kParticleRealArrays.size() + RunMaterialHistory::arrays().size();

// Calls f(a_array, b_array) for each per-particle real array of a and the same array of b: the
// set's (kParticleRealArrays), then the material history's (RunMaterialHistory::arrays()), in
// checkpoint order. A and B are ParticleSet, const or not.
template <class A, class B, class F>
void for_each_real_array_pair(A& a, B& b, F&& f) {
  for (auto member : kParticleRealArrays) f(a.*member, b.*member);
  for (const auto& array : RunMaterialHistory::arrays())
    f(a.history.*array.member, b.history.*array.member);
}

// Calls f(a_array, b_array) for each per-particle array of a and the same array of b.
template <class A, class B, class F>
void for_each_array_pair(A& a, B& b, F&& f) {
  for_each_real_array_pair(a, b, f);
  f(a.body, b.body);
  f(a.id, b.id);
}

}  // namespace fourpop
