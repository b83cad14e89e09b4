#include "fourpop/analysis/friends_of_friends.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "fourpop/error.hpp"

namespace fourpop {
namespace {

struct CellKey {
  std::int64_t ix, iy, iz;
  auto operator<=>(const CellKey&) const = default;
};

// Union-find with union by size and path halving: near-constant amortised cost per operation.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> size_;
};

// Half of the 26 neighbouring cells (lexicographically later ones): each pair of cells is
// visited once.
constexpr std::array<std::array<int, 3>, 13> kForwardNeighbours{{
    {0, 0, 1},
    {0, 1, -1},
    {0, 1, 0},
    {0, 1, 1},
    {1, -1, -1},
    {1, -1, 0},
    {1, -1, 1},
    {1, 0, -1},
    {1, 0, 0},
    {1, 0, 1},
    {1, 1, -1},
    {1, 1, 0},
    {1, 1, 1},
}};

}  // namespace

FragmentLabels find_fragments(std::span<const double> x, std::span<const double> y,
                              std::span<const double> z, double linking_length_m) {
  if (!(std::isfinite(linking_length_m) && linking_length_m > 0)) {
    throw SpecError("numerics.linking_length_factor",
                    "the friends-of-friends linking length must be finite and in (0, inf) m, got " +
                        std::to_string(linking_length_m));
  }
  const std::size_t n = x.size();
  if (y.size() != n || z.size() != n) {
    throw std::invalid_argument("find_fragments: coordinate arrays differ in length");
  }
  if (n > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("find_fragments: more particles than 32-bit labels can hold");
  }
  FragmentLabels labels;
  if (n == 0) return labels;

  double x0 = x[0], y0 = y[0], z0 = z[0];
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]))) {
      throw std::invalid_argument("find_fragments: particle " + std::to_string(i) +
                                  " has a non-finite position");
    }
    x0 = std::min(x0, x[i]);
    y0 = std::min(y0, y[i]);
    z0 = std::min(z0, z[i]);
  }
  // Cells slightly larger than the linking length, so that rounding in the division can never
  // put two linked particles more than one cell apart.
  const double cell = linking_length_m * (1.0 + 1e-9);
  const double max_index = 0x1p62;
  std::vector<std::pair<CellKey, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double fx = std::floor((x[i] - x0) / cell), fy = std::floor((y[i] - y0) / cell),
                 fz = std::floor((z[i] - z0) / cell);
    if (fx > max_index || fy > max_index || fz > max_index) {
      throw std::invalid_argument(
          "find_fragments: particle spread too large for the linking length");
    }
    keyed[i] = {CellKey{static_cast<std::int64_t>(fx), static_cast<std::int64_t>(fy),
                        static_cast<std::int64_t>(fz)},
                static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());

  // Occupied cells and the range of `keyed` each holds.
  std::vector<CellKey> cells;
  std::vector<std::uint32_t> cell_start;
  for (std::size_t k = 0; k < n; ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) {
      cells.push_back(keyed[k].first);
      cell_start.push_back(static_cast<std::uint32_t>(k));
    }
  }
  cell_start.push_back(static_cast<std::uint32_t>(n));

  const double l2 = linking_length_m * linking_length_m;
  DisjointSets sets(n);
  auto link_ranges = [&](std::uint32_t a0, std::uint32_t a1, std::uint32_t b0, std::uint32_t b1,
                         bool same_cell) {
    for (std::uint32_t a = a0; a < a1; ++a) {
      const std::uint32_t i = keyed[a].second;
      for (std::uint32_t b = same_cell ? a + 1 : b0; b < b1; ++b) {
        const std::uint32_t j = keyed[b].second;
        const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
        if (dx * dx + dy * dy + dz * dz <= l2) sets.unite(i, j);
      }
    }
  };
  for (std::size_t c = 0; c < cells.size(); ++c) {
    link_ranges(cell_start[c], cell_start[c + 1], 0, cell_start[c + 1], true);
    for (const auto& d : kForwardNeighbours) {
      const CellKey want{cells[c].ix + d[0], cells[c].iy + d[1], cells[c].iz + d[2]};
      const auto it =
          std::lower_bound(cells.begin() + static_cast<std::ptrdiff_t>(c) + 1, cells.end(), want);
      if (it == cells.end() || *it != want) continue;
      const auto other = static_cast<std::size_t>(it - cells.begin());
      link_ranges(cell_start[c], cell_start[c + 1], cell_start[other], cell_start[other + 1],
                  false);
    }
  }

  // Number fragments by their first particle so labels are independent of the union order.
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> label_of_root(n, kUnset);
  labels.fragment.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t root = sets.find(i);
    if (label_of_root[root] == kUnset) label_of_root[root] = labels.count++;
    labels.fragment[i] = label_of_root[root];
  }
  return labels;
}

FragmentLabels find_fragments(const ParticleSet& particles, double linking_length_m) {
  return find_fragments(particles.x, particles.y, particles.z, linking_length_m);
}

FragmentMembers fragment_members(const FragmentLabels& labels) {
  FragmentMembers members;
  members.offset.assign(labels.count + 1, 0);
  for (const std::uint32_t f : labels.fragment) ++members.offset[f + 1];
  std::partial_sum(members.offset.begin(), members.offset.end(), members.offset.begin());
  members.member.resize(labels.fragment.size());
  std::vector<std::uint32_t> next(members.offset.begin(), members.offset.end() - 1);
  for (std::uint32_t i = 0; i < labels.fragment.size(); ++i) {
    members.member[next[labels.fragment[i]]++] = i;
  }
  return members;
}

}  // namespace fourpop
