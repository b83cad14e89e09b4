#pragma once
// Test oracle: the obvious O(N²) neighbour search the cell list (and the fast pair pass, through
// its list) is tested against. Not part of the core: nothing but tests needs it.
#include <cstdint>
#include <span>

#include "fourpop/neighbour/neighbour_list.hpp"

namespace fourpop::testing {

// A FULL list: j is a neighbour of i when |x_i − x_j| < support_factor · (h_i + h_j)/2 + skin.
inline NeighbourList brute_force_neighbours(std::span<const double> x, std::span<const double> y,
                                            std::span<const double> z, std::span<const double> h,
                                            double support_factor, double skin = 0) {
  NeighbourList list;
  const std::size_t n = x.size();
  list.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
      const double support = 0.5 * support_factor * (h[i] + h[j]) + skin;
      if (dx * dx + dy * dy + dz * dz < support * support)
        list.neighbours.push_back(std::uint32_t(j));
    }
    list.offsets[i + 1] = list.neighbours.size();
  }
  return list;
}

}  // namespace fourpop::testing
