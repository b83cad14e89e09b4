// docs/model.md §9: neighbour search equal to brute force, on random, lattice and spread-out sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "fourpop/neighbour/cell_list.hpp"
#include "support/brute_force_neighbours.hpp"

namespace fourpop {
namespace {

using testing::brute_force_neighbours;

struct Points {
  std::vector<double> x, y, z, h;
  void add(double a, double b, double c, double s) {
    x.push_back(a), y.push_back(b), z.push_back(c), h.push_back(s);
  }
};

std::vector<std::vector<std::uint32_t>> rows(const NeighbourList& list) {
  std::vector<std::vector<std::uint32_t>> out(list.particles());
  for (std::size_t i = 0; i < out.size(); ++i) {
    auto r = list.row(i);
    out[i].assign(r.begin(), r.end());
    std::sort(out[i].begin(), out[i].end());
  }
  return out;
}

void expect_equal_to_brute_force(const Points& p, int threads) {
  const double support = 2.0;
  const double cell = support * *std::max_element(p.h.begin(), p.h.end());
  CellList cells;
  cells.build(p.x, p.y, p.z, cell);
  NeighbourList fast;
  cells.neighbours(p.x, p.y, p.z, p.h, support, threads, fast);
  const NeighbourList slow = brute_force_neighbours(p.x, p.y, p.z, p.h, support);
  ASSERT_EQ(fast.particles(), p.x.size());
  EXPECT_EQ(fast.interactions(), slow.interactions());
  EXPECT_EQ(rows(fast), rows(slow));
  // The spatial order is a permutation.
  std::vector<std::uint32_t> order(cells.spatial_order().begin(), cells.spatial_order().end());
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
}

TEST(CellList, RandomPointsWithVariableSmoothingLength) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05), hs(0.002, 0.004);
  Points p;
  for (int i = 0; i < 3000; ++i) p.add(u(rng), u(rng), u(rng), hs(rng));
  expect_equal_to_brute_force(p, 1);
  expect_equal_to_brute_force(p, 2);
}

TEST(CellList, LatticeWithNeighboursExactlyAtCellEdges) {
  // Lattice points at multiples of the spacing put many pairs exactly on cell boundaries, and
  // h = 1.25 Δx gives pairs at 2.5 Δx, just outside the support, at the √(6.25) distance.
  Points p;
  const double dx = 0.001;
  for (int i = 0; i < 14; ++i)
    for (int j = 0; j < 14; ++j)
      for (int k = 0; k < 14; ++k) p.add(i * dx, j * dx, k * dx, 1.25 * dx);
  expect_equal_to_brute_force(p, 2);
}

TEST(CellList, SpreadOverTheRemovalSphere) {
  // Two clumps 30 m apart and stragglers over a 40 m cube at 5 mm cells: a dense grid would need
  // 10¹¹ cells; the sparse list holds one entry per particle.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> clump(0.0, 0.01);
  std::uniform_real_distribution<double> wide(-20.0, 20.0);
  Points p;
  for (int i = 0; i < 1500; ++i) p.add(clump(rng), clump(rng), clump(rng), 0.0025);
  for (int i = 0; i < 1500; ++i) p.add(30 + clump(rng), clump(rng), clump(rng), 0.0025);
  for (int i = 0; i < 500; ++i) p.add(wide(rng), wide(rng), wide(rng), 0.0025);
  // Stragglers in pairs so that some far-out particles do have neighbours.
  for (int i = 0; i < 100; ++i) {
    const double a = wide(rng), b = wide(rng), c = wide(rng);
    p.add(a, b, c, 0.0025);
    p.add(a + 0.003, b, c, 0.0025);
  }
  expect_equal_to_brute_force(p, 2);
  CellList cells;
  cells.build(p.x, p.y, p.z, 0.005);
  EXPECT_LE(cells.occupied_cells(), p.x.size());
}

// The integrator's use: a skin, so cells wider than the support, where whole cells beyond the
// reach of a particle are skipped; and points beyond 2²¹ cells from the origin, whose clamped
// coordinates put them outside their cell's box (no cell may be skipped for them).
TEST(CellList, WithASkinAndClampedCoordinates) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 0.03), hs(0.0015, 0.002);
  Points p;
  for (int i = 0; i < 3000; ++i) p.add(u(rng), u(rng), u(rng), hs(rng));
  // 2²¹ cells of 4.4 mm are 9.2 km: a pair of points at 15 km and one at 20 km.
  p.add(15000.0, 0.01, 0.01, 0.002);
  p.add(15000.001, 0.01, 0.01, 0.002);
  p.add(20000.0, 0.01, 0.01, 0.002);
  const double support = 2.0, skin = 0.0004;
  const double max_h = *std::max_element(p.h.begin(), p.h.end());
  CellList cells;
  cells.build(p.x, p.y, p.z, support * max_h + skin);
  for (int threads : {1, 2}) {
    NeighbourList fast;
    cells.neighbours(p.x, p.y, p.z, p.h, support, threads, fast, skin);
    const NeighbourList slow = brute_force_neighbours(p.x, p.y, p.z, p.h, support, skin);
    EXPECT_EQ(rows(fast), rows(slow));
  }
}

// The integrator's pruned list: the entries of a list with a wide skin that are within a
// narrower one now are the list the narrower skin gives, in the same order, for any thread count.
TEST(NeighbourList, PruneKeepsExactlyThePairsWithinTheNarrowerSkin) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 0.03), hs(0.0015, 0.002);
  Points p;
  for (int i = 0; i < 3000; ++i) p.add(u(rng), u(rng), u(rng), hs(rng));
  const double support = 2.0, wide = 0.0008, narrow = 0.0001;
  const double max_h = *std::max_element(p.h.begin(), p.h.end());
  CellList cells;
  cells.build(p.x, p.y, p.z, support * max_h + wide);
  NeighbourList verlet, direct;
  cells.neighbours(p.x, p.y, p.z, p.h, support, 1, verlet, wide);
  cells.neighbours(p.x, p.y, p.z, p.h, support, 1, direct, narrow);
  ASSERT_LT(direct.interactions(), verlet.interactions());
  for (int threads : {1, 2, 3}) {
    NeighbourList pruned;
    prune(verlet, p.x, p.y, p.z, p.h, support, narrow, threads, pruned);
    EXPECT_EQ(pruned.offsets, direct.offsets);
    EXPECT_EQ(pruned.neighbours, direct.neighbours);
  }
}

TEST(CellList, SameListForAnyThreadCount) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 0.04);
  Points p;
  for (int i = 0; i < 4000; ++i) p.add(u(rng), u(rng), u(rng), 0.002);
  CellList cells;
  cells.build(p.x, p.y, p.z, 0.004);
  NeighbourList one, two, three;
  cells.neighbours(p.x, p.y, p.z, p.h, 2.0, 1, one);
  cells.neighbours(p.x, p.y, p.z, p.h, 2.0, 2, two);
  cells.neighbours(p.x, p.y, p.z, p.h, 2.0, 3, three);
  EXPECT_EQ(one.offsets, two.offsets);
  EXPECT_EQ(one.neighbours, two.neighbours);
  EXPECT_EQ(one.neighbours, three.neighbours);
}

TEST(CellList, MortonKeyInterleavesBits) {
  EXPECT_EQ(morton_key(1, 0, 0), 1u);
  EXPECT_EQ(morton_key(0, 1, 0), 2u);
  EXPECT_EQ(morton_key(0, 0, 1), 4u);
  EXPECT_EQ(morton_key(3, 3, 3), 63u);
}

}  // namespace
}  // namespace fourpop
