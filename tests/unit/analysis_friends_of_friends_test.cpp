// The fast fragment finder (hashed cells + union-find) against the slow, obvious one: an O(N²)
// flood fill over all pairs (docs/design.md §7, docs/model.md §9). Both number fragments by their
// first particle, so the labels must agree exactly, not just up to renaming.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "fourpop/analysis/friends_of_friends.hpp"
#include "fourpop/error.hpp"

namespace fourpop {
namespace {

struct Points {
  std::vector<double> x, y, z;
  void add(double a, double b, double c) {
    x.push_back(a);
    y.push_back(b);
    z.push_back(c);
  }
};

FragmentLabels flood_fill(const Points& p, double linking_length) {
  const std::size_t n = p.x.size();
  FragmentLabels labels;
  constexpr std::uint32_t kUnset = UINT32_MAX;
  labels.fragment.assign(n, kUnset);
  std::vector<std::size_t> stack;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (labels.fragment[seed] != kUnset) continue;
    const std::uint32_t label = labels.count++;
    labels.fragment[seed] = label;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      for (std::size_t j = 0; j < n; ++j) {
        if (labels.fragment[j] != kUnset) continue;
        const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
        if (dx * dx + dy * dy + dz * dz <= linking_length * linking_length) {
          labels.fragment[j] = label;
          stack.push_back(j);
        }
      }
    }
  }
  return labels;
}

double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1p-53;
}

void expect_same_as_flood_fill(const Points& p, double linking_length) {
  const FragmentLabels fast = find_fragments(p.x, p.y, p.z, linking_length);
  const FragmentLabels slow = flood_fill(p, linking_length);
  ASSERT_EQ(fast.count, slow.count);
  ASSERT_EQ(fast.fragment, slow.fragment);
}

TEST(FriendsOfFriends, RandomSetsAtSeveralDensitiesMatchFloodFill) {
  std::mt19937_64 rng(20110611);
  // From mostly isolated particles to one percolating cluster: mean neighbours inside the linking
  // sphere 4/3 π L³ n from about 0.1 to 10 (the percolation threshold is near 2.7).
  for (const double linking_length : {0.02, 0.05, 0.08, 0.12, 0.2}) {
    Points p;
    for (int i = 0; i < 1500; ++i) p.add(uniform(rng), uniform(rng), uniform(rng));
    SCOPED_TRACE(linking_length);
    expect_same_as_flood_fill(p, linking_length);
  }
}

TEST(FriendsOfFriends, SparseSetSpreadOverTwentyMetres) {
  // Clumps of a lattice body scattered over ±20 m (the removal radius): millions of empty cells
  // that a dense grid would allocate, and negative coordinates.
  std::mt19937_64 rng(7);
  Points p;
  const double dx = 0.0026, h = 1.2 * dx;
  for (int clump = 0; clump < 40; ++clump) {
    const double cx = 40 * uniform(rng) - 20, cy = 40 * uniform(rng) - 20,
                 cz = 40 * uniform(rng) - 20;
    const int side = 1 + clump % 5;
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        for (int k = 0; k < side; ++k) p.add(cx + i * dx, cy + j * dx, cz + k * dx);
  }
  for (int i = 0; i < 300; ++i) p.add(40 * uniform(rng) - 20, 40 * uniform(rng) - 20, 0.0);
  expect_same_as_flood_fill(p, 2 * h);
  const FragmentLabels labels = find_fragments(p.x, p.y, p.z, 2 * h);
  EXPECT_GE(labels.count, 300u);  // at least the clumps minus chance overlaps plus the singles
}

TEST(FriendsOfFriends, LinkingIsInclusiveAndExact) {
  // A chain spaced exactly at the linking length is one fragment; a hair more breaks it into
  // single particles. Positions are multiples of a power of two, so the distances are exact.
  Points chain, broken;
  const double l = 0.25;
  for (int i = 0; i < 10; ++i) {
    chain.add(i * l, 0, 0);
    broken.add(i * (l * (1 + 1e-12)), 0, 0);
  }
  EXPECT_EQ(find_fragments(chain.x, chain.y, chain.z, l).count, 1u);
  EXPECT_EQ(find_fragments(broken.x, broken.y, broken.z, l).count, 10u);
  expect_same_as_flood_fill(chain, l);
}

TEST(FriendsOfFriends, StructuredBodiesAndDiagonalContacts) {
  // Two lattice blocks touching only along a cell diagonal, plus a third block far away.
  Points p;
  const double dx = 0.01, l = 2.4 * 0.012;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) {
        p.add(i * dx, j * dx, k * dx);
        p.add(0.05 + 0.016 + i * dx, 0.05 + 0.016 + j * dx, 0.05 + 0.016 + k * dx);
        p.add(1 + i * dx, j * dx, k * dx);
      }
  expect_same_as_flood_fill(p, l);
  EXPECT_EQ(find_fragments(p.x, p.y, p.z, l).count, 2u);  // diagonal gap 0.016√3 = 0.0277 < l
}

TEST(FriendsOfFriends, MembersListEveryParticleOnce) {
  Points p;
  for (int i = 0; i < 50; ++i) p.add(i % 7 * 0.3, i / 7 * 0.3, 0);
  const FragmentLabels labels = find_fragments(p.x, p.y, p.z, 0.31);
  const FragmentMembers members = fragment_members(labels);
  std::size_t total = 0;
  for (std::uint32_t f = 0; f < labels.count; ++f) {
    for (const std::uint32_t i : members.of(f)) EXPECT_EQ(labels.fragment[i], f);
    total += members.size(f);
  }
  EXPECT_EQ(total, p.x.size());
}

TEST(FriendsOfFriends, RefusesBadLinkingLengthAndPositions) {
  Points p;
  p.add(0, 0, 0);
  EXPECT_THROW(find_fragments(p.x, p.y, p.z, 0.0), SpecError);
  EXPECT_THROW(find_fragments(p.x, p.y, p.z, std::nan("")), SpecError);
  p.add(std::nan(""), 0, 0);
  EXPECT_THROW(find_fragments(p.x, p.y, p.z, 1.0), std::invalid_argument);
  const Points empty;
  EXPECT_EQ(find_fragments(empty.x, empty.y, empty.z, 1.0).count, 0u);
}

}  // namespace
}  // namespace fourpop
