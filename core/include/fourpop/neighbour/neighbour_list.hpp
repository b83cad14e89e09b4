#pragma once
// A neighbour list in compressed-row form. It is a FULL list: j appears in i's row and i in j's.
// Each particle then accumulates its own sums in a fixed order, so every loop over the list is
// deterministic for any thread count and needs no atomics; the price is evaluating each pair
// twice. Built once per step and reused by both SPH loops of that step.
#include <cstdint>
#include <span>
#include <vector>

namespace fourpop {

struct NeighbourList {
  std::vector<std::uint64_t> offsets;    // row i is neighbours[offsets[i] .. offsets[i+1])
  std::vector<std::uint32_t> neighbours; // particle indices j != i

  std::size_t particles() const noexcept { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t interactions() const noexcept { return neighbours.size(); }
  std::span<const std::uint32_t> row(std::size_t i) const noexcept {
    return {neighbours.data() + offsets[i], neighbours.data() + offsets[i + 1]};
  }
};

// The obvious O(N²) search, the reference the cell list is tested against: j is a neighbour of
// i when |x_i − x_j| < support_factor · (h_i + h_j)/2.
NeighbourList brute_force_neighbours(std::span<const double> x, std::span<const double> y,
                                     std::span<const double> z, std::span<const double> h,
                                     double support_factor);

}  // namespace fourpop
