#pragma once
// The fragment LABELLER (docs/model.md §6): friends-of-friends on particle positions. Two particles
// closer than the linking length are friends; a fragment is a connected component of the
// friendship graph. The population classifier (four_populations, guttler_classes) is separate.
#include <cstdint>
#include <span>
#include <vector>

#include "fourpop/sph/particles.hpp"

namespace fourpop {

struct FragmentLabels {
  // fragment[i] is the fragment of particle i, numbered 0..count-1 in order of each fragment's
  // first particle (so the labelling does not depend on the union-find's internal choices).
  std::vector<std::uint32_t> fragment;
  std::uint32_t count = 0;
};

// Friends-of-friends with a hashed grid of cells of edge `linking_length_m` and union-find:
// O(N log N) (a sort of the occupied cells), memory O(N) however sparse the particles are (they
// may spread over the 20 m removal radius). Pairs with |r_i − r_j| <= linking_length_m are linked.
// Throws SpecError("numerics.linking_length_factor") for a linking length that is not finite and
// positive, and std::invalid_argument for a non-finite position.
FragmentLabels find_fragments(const ParticleSet& particles, double linking_length_m);

// The same on bare coordinate arrays (the particle set's x, y, z).
FragmentLabels find_fragments(std::span<const double> x, std::span<const double> y,
                              std::span<const double> z, double linking_length_m);

// Particle indices of every fragment, as compressed rows: the members of fragment f are
// member[offset[f]] .. member[offset[f+1]-1], in increasing particle index.
struct FragmentMembers {
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> member;
  std::uint32_t size(std::uint32_t f) const { return offset[f + 1] - offset[f]; }
  std::span<const std::uint32_t> of(std::uint32_t f) const {
    return {member.data() + offset[f], member.data() + offset[f + 1]};
  }
};
FragmentMembers fragment_members(const FragmentLabels& labels);

}  // namespace fourpop
