#pragma once
// The neighbour module's one way to write a CSR list in parallel and deterministically: each
// thread takes a static contiguous block of rows, writes them into its own buffer, and the
// buffers are concatenated in thread order, so the list is the same for every thread count.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "fourpop/neighbour/neighbour_list.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fourpop {

// Rows 0..n−1 of `out`. bound(i) is at least the number of entries of row i; fill(i, row)
// writes them to `row` (which has room for bound(i)) and returns how many it wrote. Each
// thread's buffer starts with room for `expected_per_row` entries a row and grows as needed.
template <class Bound, class Fill>
void write_rows_in_parallel(std::size_t n, int threads, std::size_t expected_per_row,
                            const Bound& bound, const Fill& fill, NeighbourList& out) {
  out.offsets.assign(n + 1, 0);
  const int team = std::max(threads, 1);
  std::vector<std::vector<std::uint32_t>> buffers(static_cast<std::size_t>(team));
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
    const std::size_t begin = n * std::size_t(t) / std::size_t(used);
    const std::size_t end = n * std::size_t(t + 1) / std::size_t(used);
    first_row[std::size_t(t)] = begin;
    auto& local = buffers[std::size_t(t)];
    local.resize((end - begin) * expected_per_row);
    std::size_t filled = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t room = bound(i);
      if (local.size() < filled + room) local.resize(2 * (filled + room));
      const std::size_t count = fill(i, local.data() + filled);
      filled += count;
      out.offsets[i + 1] = count;
    }
    local.resize(filled);
  }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.neighbours.resize(out.offsets[n]);
#pragma omp parallel for schedule(static, 1) num_threads(team)
  for (int t = 0; t < team; ++t) {
    const auto& local = buffers[std::size_t(t)];
    std::copy(local.begin(), local.end(),
              out.neighbours.begin() + std::ptrdiff_t(out.offsets[first_row[std::size_t(t)]]));
  }
}

}  // namespace fourpop
