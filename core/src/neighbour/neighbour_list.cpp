#include "fourpop/neighbour/neighbour_list.hpp"

#include "rows_in_parallel.hpp"

namespace fourpop {

void prune(const NeighbourList& list, std::span<const double> x, std::span<const double> y,
           std::span<const double> z, std::span<const double> h, double support_factor, double skin,
           int threads, NeighbourList& out) {
  const double half_support = 0.5 * support_factor;
  auto entries = [&](std::size_t i) { return list.row(i).size(); };
  auto fill = [&](std::size_t i, std::uint32_t* row) {
    const double xi = x[i], yi = y[i], zi = z[i], hi = h[i];
    std::size_t count = 0;
    // Branch-free: every entry is written, the count advances for the kept ones.
    for (std::uint32_t j : list.row(i)) {
      const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
      const double support = half_support * (hi + h[j]) + skin;
      row[count] = j;
      count += dx * dx + dy * dy + dz * dz < support * support;
    }
    return count;
  };
  const std::size_t n = list.particles();
  write_rows_in_parallel(n, threads, n ? list.interactions() / n + 1 : 0, entries, fill, out);
}

}  // namespace fourpop
