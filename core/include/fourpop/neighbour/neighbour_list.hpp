#pragma once
// A full neighbour list in compressed-row form: j in i's row and i in j's, so each particle sums
// its own terms in a fixed order, deterministic for any thread count. The integrator keeps one
// with a skin over several steps (its Verlet list, docs/numerics.md); the analysis and the
// readable reference rate functions use one without.
#include <cstdint>
#include <span>
#include <vector>

namespace fourpop {

struct NeighbourList {
  std::vector<std::uint64_t> offsets;     // row i is neighbours[offsets[i] .. offsets[i+1])
  std::vector<std::uint32_t> neighbours;  // particle indices j != i

  std::size_t particles() const noexcept { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t interactions() const noexcept { return neighbours.size(); }
  std::span<const std::uint32_t> row(std::size_t i) const noexcept {
    return {neighbours.data() + offsets[i], neighbours.data() + offsets[i + 1]};
  }
};

// The entries of `list` whose pair is now within support_factor · (h_i + h_j)/2 + skin, in their
// order: the integrator's pruned list, taken from its Verlet list with a smaller skin
// (docs/numerics.md, "Verlet list"). Rows are filtered in parallel on `threads` threads; the
// result is the same for every thread count.
void prune(const NeighbourList& list, std::span<const double> x, std::span<const double> y,
           std::span<const double> z, std::span<const double> h, double support_factor, double skin,
           int threads, NeighbourList& out);

}  // namespace fourpop
