#include "fourpop/neighbour/neighbour_list.hpp"

#include <algorithm>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fourpop {

void prune(const NeighbourList& list, std::span<const double> x, std::span<const double> y,
           std::span<const double> z, std::span<const double> h, double support_factor, double skin,
           int threads, NeighbourList& out) {
  const std::size_t n = list.particles();
  const double half_support = 0.5 * support_factor;
  out.offsets.assign(n + 1, 0);
  const int team = std::max(threads, 1);
  std::vector<std::vector<std::uint32_t>> kept(static_cast<std::size_t>(team));
  std::vector<std::size_t> first_row(static_cast<std::size_t>(team) + 1, n);
#pragma omp parallel num_threads(team)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num();
    const int used = omp_get_num_threads();
#else
    const int t = 0;
    const int used = 1;
#endif
    // Static contiguous blocks of rows: thread t's rows are consecutive in the output.
    const std::size_t begin = n * std::size_t(t) / std::size_t(used);
    const std::size_t end = n * std::size_t(t + 1) / std::size_t(used);
    first_row[std::size_t(t)] = begin;
    auto& local = kept[std::size_t(t)];
    local.resize(list.offsets[end] - list.offsets[begin]);
    std::size_t filled = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const double xi = x[i], yi = y[i], zi = z[i], hi = h[i];
      std::size_t count = 0;
      std::uint32_t* row = local.data() + filled;
      // Branch-free: every entry is written, the count advances for the kept ones.
      for (std::uint32_t j : list.row(i)) {
        const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
        const double support = half_support * (hi + h[j]) + skin;
        row[count] = j;
        count += dx * dx + dy * dy + dz * dz < support * support;
      }
      filled += count;
      out.offsets[i + 1] = count;
    }
    local.resize(filled);
  }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.neighbours.resize(out.offsets[n]);
#pragma omp parallel for schedule(static, 1) num_threads(team)
  for (int t = 0; t < team; ++t) {
    const auto& local = kept[std::size_t(t)];
    std::copy(local.begin(), local.end(),
              out.neighbours.begin() + std::ptrdiff_t(out.offsets[first_row[std::size_t(t)]]));
  }
}

}  // namespace fourpop
