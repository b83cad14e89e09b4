// Re-analysing a run's snapshot (analyse_snapshot, `fourpop analyse`): the last snapshot with the
// run's own analysis choices gives the run's populations, and another linking length gives a
// partition that can only merge fragments as the length grows.
#include <gtest/gtest.h>

#include <filesystem>

#include "fourpop/collision.hpp"
#include "support/temp_dir.hpp"

namespace fourpop {
namespace {

// The core tests' smallest collision (3 cm target, 1.5 cm projectile, Δx = 5 mm), two snapshots
// (t = 0 and the end) in `dir`; returns the run's outcome.
Outcome run_with_snapshots(const testing::TempDir& dir, double velocity, double end_time,
                           std::uint32_t threads, Numerics* numerics = nullptr) {
  CollisionSpec spec;
  spec.target = {0.03, 0.35, {0, 0, 0}};
  spec.projectile = {0.015, 0.35, {0, 0, 0}};
  spec.velocity_mps = velocity;
  spec.lattice_spacing_m = 0.005;
  spec.end_time_s = end_time;
  spec.numerics.threads = threads;
  spec.snapshots = {dir.path().string(), 2};
  if (numerics) *numerics = spec.numerics;
  return run_collision(spec, {}, {});
}

TEST(SnapshotAnalysis, TheLastSnapshotGivesTheRunsPopulationsAndLongerLinksMergeFragments) {
  testing::TempDir dir;
  Numerics numerics;
  const Outcome run = run_with_snapshots(dir, 3.0, 0.004, 2, &numerics);
  const Snapshot initial = read_snapshot(snapshot_path(dir.path().string(), 0));
  const Snapshot last = read_snapshot(snapshot_path(dir.path().string(), 1));
  ASSERT_EQ(initial.time_s, 0.0);
  ASSERT_NEAR(last.time_s, 0.004, 1e-12);

  // Same state, same choices: the same populations to round-off (the sums run in another order).
  const Outcome again = analyse_snapshot(initial, last, numerics);
  const double total = run.initial.target_mass_kg + run.initial.projectile_mass_kg;
  EXPECT_NEAR(again.largest.mass_kg, run.largest.mass_kg, 1e-12 * total);
  EXPECT_NEAR(again.second.mass_kg, run.second.mass_kg, 1e-12 * total);
  EXPECT_NEAR(again.power_law.mass_kg, run.power_law.mass_kg, 1e-12 * total);
  EXPECT_NEAR(again.sub_resolution.mass_kg, run.sub_resolution.mass_kg, 1e-12 * total);
  EXPECT_EQ(again.largest.particles, run.largest.particles);
  EXPECT_NEAR(again.energy.initial_j, run.energy.initial_j, 1e-12 * run.energy.initial_j);
  EXPECT_NEAR(again.largest.filling_factor_mean, run.largest.filling_factor_mean, 1e-12);
  // Not settled at the 4 ms cap: the run is UNRESOLVED, the re-analysis classifies as it stands.
  EXPECT_EQ(run.classification.broad, BroadClass::unresolved);
  EXPECT_NE(again.classification.broad, BroadClass::unresolved);

  // Friends-of-friends with a longer linking length can only join fragments.
  Numerics longer = numerics, shorter = numerics;
  longer.linking_length_factor = 3.0;
  shorter.linking_length_factor = 1.0;
  const Outcome joined = analyse_snapshot(initial, last, longer);
  const Outcome split = analyse_snapshot(initial, last, shorter);
  EXPECT_GE(joined.largest.mass_kg, again.largest.mass_kg);
  EXPECT_LE(split.largest.mass_kg, again.largest.mass_kg);
  EXPECT_GE(split.fragments.size(), again.fragments.size());
}

TEST(SnapshotAnalysis, ParticlesMissingFromTheStateCountAsRemoved) {
  testing::TempDir dir;
  Numerics numerics;
  run_with_snapshots(dir, 1.0, 0.001, 1, &numerics);
  const Snapshot initial = read_snapshot(snapshot_path(dir.path().string(), 0));
  Snapshot state = read_snapshot(snapshot_path(dir.path().string(), 1));
  // Drop the last three particles, as a removal radius would.
  ParticleSet kept;
  for (std::size_t i = 0; i + 3 < state.particles.size(); ++i)
    kept.push_back_from(state.particles, i);
  state.particles = kept;
  const Outcome o = analyse_snapshot(initial, state, numerics);
  EXPECT_GT(o.removed_mass_kg, 0.0);
  EXPECT_NEAR(o.removed_mass_kg, 3 * initial.particles.mass.back(), 1e-12);
}

}  // namespace
}  // namespace fourpop
