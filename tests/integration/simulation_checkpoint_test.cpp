// Checkpoints of a whole run (simulate() with CheckpointOptions; docs/deploy.md, "Checkpoints"): a
// run stopped with a checkpoint and resumed in a new simulate() call ends in the same state, bit
// for bit, as one that ran through (1 and 2 threads); the stop falls after a re-sort, on a
// Verlet list built steps before (so the lists are rebuilt from the saved positions), and once
// right after a removal (the list left invalid); a corrupt, truncated or other-spec checkpoint is
// refused with the reason and the run starts from step 0 and completes.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fourpop/error.hpp"
#include "fourpop/integrate/kick_drift_kick.hpp"
#include "fourpop/io/checkpoint.hpp"
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "fourpop/simulation.hpp"
#include "fourpop/sph/conserved_quantities.hpp"
#include "support/temp_dir.hpp"

namespace fourpop {
namespace {

namespace fs = std::filesystem;

// A head-on collision of 1.6 cm on 1.2 cm at Δx = 4 mm (384 particles, 4 ms: ~100 steps), or,
// for more than one thread, of 4.4 cm on 3 cm (~7,000 particles, above KickDriftKick::kSerialBelow,
// so the stepper's loops run on every thread; 1.8 ms: ~40 steps). The removal sphere is drawn
// just inside the farthest particle, so a few particles leave at the first step and the removed
// set is part of the state.
CollisionSpec small_spec(std::uint32_t threads) {
  CollisionSpec spec;
  const bool large = threads > 1;
  spec.target = {large ? 0.044 : 0.016, 0.35, {0, 0, 0}};
  spec.projectile = {large ? 0.03 : 0.012, 0.35, {0, 0, 0}};
  spec.velocity_mps = 1.0;
  spec.lattice_spacing_m = 0.004;
  spec.end_time_s = large ? 0.0018 : 0.004;
  spec.numerics.threads = threads;
  // A short settling window, so that checks (part of the saved state) fall before the stop.
  spec.numerics.settling_window_crossings = 2;
  const MaterialParameters material = material_preset(spec.material.preset);
  const ParticleSet p = make_collision_bodies(spec, material).particles;
  const Vec3 c = centre_of_mass(p);
  double farthest = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    farthest = std::max(farthest, std::hypot(p.x[i] - c[0], p.y[i] - c[1], p.z[i] - c[2]));
  spec.numerics.removal_radius_m = 0.995 * farthest;
  return spec;
}

// The first step after `after` that simulate() takes on a Verlet list built at an earlier step
// (the stepper driven as simulate() drives it: steps up to the cap, removal after each).
std::uint64_t first_step_on_an_old_list(const CollisionSpec& spec, std::uint64_t after) {
  const MaterialParameters material = material_preset(spec.material.preset);
  ParticleSet p = make_collision_bodies(spec, material).particles;
  const Vec3 centre = centre_of_mass(p);
  KickDriftKick stepper(p, material, spec.numerics);
  for (;;) {
    stepper.step(*spec.end_time_s - stepper.time());
    stepper.remove_beyond(centre, spec.numerics.removal_radius_m);
    if (stepper.steps() > after && stepper.neighbour_list_uses() > 1) return stepper.steps();
  }
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same_particles(const ParticleSet& a, const ParticleSet& b, const char* which) {
  ASSERT_EQ(a.size(), b.size()) << which;
  for_each_real_array_pair(
      a, b, [which](const auto& x, const auto& y) { EXPECT_TRUE(same_bits(x, y)) << which; });
  EXPECT_EQ(a.body, b.body) << which;
  EXPECT_EQ(a.id, b.id) << which;
}

// Everything of the result but the wall times: the states, the diagnostics, the settling.
void expect_same_result(const SimulationResult& a, const SimulationResult& b) {
  expect_same_particles(a.initial, b.initial, "initial");
  expect_same_particles(a.particles, b.particles, "particles");
  expect_same_particles(a.removed, b.removed, "removed");
  const SimulationDiagnostics &d = a.diagnostics, &e = b.diagnostics;
  EXPECT_EQ(d.steps, e.steps);
  EXPECT_EQ(d.rejected_steps, e.rejected_steps);
  EXPECT_EQ(d.removed_particles, e.removed_particles);
  EXPECT_EQ(d.steps_by_limiter, e.steps_by_limiter);
  EXPECT_EQ(d.settling_checks, e.settling_checks);
  const double da[] = {d.simulated_time_s,
                       d.min_time_step_s,
                       d.linear_momentum_error,
                       d.angular_momentum_error,
                       d.mean_neighbours,
                       d.mean_time_step_s,
                       d.mean_courant_time_step_s,
                       d.viscous_dissipation_j,
                       d.compaction_dissipation_j,
                       d.expansion_dissipation_j,
                       d.von_mises_dissipation_j,
                       d.elastic_residual_j,
                       d.artificial_stress_work_j,
                       d.stored_elastic_energy_j,
                       d.stress_work_residual_j,
                       d.energy_budget_error_j,
                       d.restitution,
                       d.peak_restitution,
                       d.neck_min_pressure_over_tensile_strength,
                       d.neck_max_tension_over_tensile_strength,
                       d.peak_stored_elastic_energy_j};
  const double ea[] = {e.simulated_time_s,
                       e.min_time_step_s,
                       e.linear_momentum_error,
                       e.angular_momentum_error,
                       e.mean_neighbours,
                       e.mean_time_step_s,
                       e.mean_courant_time_step_s,
                       e.viscous_dissipation_j,
                       e.compaction_dissipation_j,
                       e.expansion_dissipation_j,
                       e.von_mises_dissipation_j,
                       e.elastic_residual_j,
                       e.artificial_stress_work_j,
                       e.stored_elastic_energy_j,
                       e.stress_work_residual_j,
                       e.energy_budget_error_j,
                       e.restitution,
                       e.peak_restitution,
                       e.neck_min_pressure_over_tensile_strength,
                       e.neck_max_tension_over_tensile_strength,
                       e.peak_stored_elastic_energy_j};
  for (std::size_t k = 0; k < std::size(da); ++k)
    EXPECT_TRUE(same_bits(da[k], ea[k])) << "diagnostic " << k << ": " << da[k] << " vs " << ea[k];
  ASSERT_EQ(d.restitution_history.size(), e.restitution_history.size());
  for (std::size_t k = 0; k < d.restitution_history.size(); ++k) {
    EXPECT_TRUE(same_bits(d.restitution_history[k].first, e.restitution_history[k].first));
    EXPECT_TRUE(same_bits(d.restitution_history[k].second, e.restitution_history[k].second));
  }
  ASSERT_EQ(d.contact_history.size(), e.contact_history.size());
  for (std::size_t k = 0; k < d.contact_history.size(); ++k) {
    const ContactSample &c = d.contact_history[k], &f = e.contact_history[k];
    EXPECT_TRUE(same_bits(c.time_s, f.time_s));
    EXPECT_EQ(c.neck_particles, f.neck_particles);
    EXPECT_TRUE(
        same_bits(c.min_pressure_over_tensile_strength, f.min_pressure_over_tensile_strength));
    EXPECT_TRUE(
        same_bits(c.max_tension_over_tensile_strength, f.max_tension_over_tensile_strength));
    EXPECT_TRUE(same_bits(c.stored_elastic_energy_j, f.stored_elastic_energy_j));
  }
  EXPECT_EQ(a.settling.settled, b.settling.settled);
  EXPECT_TRUE(same_bits(a.settling.settled_time_s, b.settling.settled_time_s));
  EXPECT_EQ(a.settling.stop_reason, b.settling.stop_reason);
  EXPECT_EQ(a.settling.not_settled_reason, b.settling.not_settled_reason);
  EXPECT_EQ(a.settling.description, b.settling.description);
}

struct Events {
  std::vector<CheckpointEvent> seen;
  CheckpointCallback callback() {
    return [this](const CheckpointEvent& e) { seen.push_back(e); };
  }
  std::vector<CheckpointEvent::Kind> kinds() const {
    std::vector<CheckpointEvent::Kind> k;
    for (const CheckpointEvent& e : seen) k.push_back(e.kind);
    return k;
  }
};

using Kind = CheckpointEvent::Kind;

// Runs `spec` to a checkpoint at `step` (expects Checkpointed; `stopped_at_s` gets its time), then
// resumes it to the end.
SimulationResult interrupted_and_resumed(const CollisionSpec& spec, const std::string& path,
                                         std::uint64_t step, double* stopped_at_s = nullptr) {
  Events first;
  CheckpointOptions stop_at;
  stop_at.path = path;
  stop_at.stop_at_step = step;
  stop_at.on_event = first.callback();
  try {
    simulate(spec, {}, {}, stop_at);
    ADD_FAILURE() << "the run did not stop at step " << step;
  } catch (const Checkpointed& c) {
    EXPECT_EQ(c.step(), step);
    EXPECT_EQ(c.path(), path);
    if (stopped_at_s) *stopped_at_s = c.time_s();
  }
  EXPECT_EQ(first.kinds(), (std::vector<Kind>{Kind::started, Kind::written}));
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(checkpoint_temporary_path(path)));

  Events second;
  CheckpointOptions resume;
  resume.path = path;
  resume.on_event = second.callback();
  SimulationResult resumed = simulate(spec, {}, {}, resume);
  EXPECT_EQ(second.kinds(), (std::vector<Kind>{Kind::resumed}));
  if (!second.seen.empty()) {
    EXPECT_EQ(second.seen[0].step, step);
    EXPECT_NE(second.seen[0].message.find("resumed from checkpoint " + path + " at step " +
                                          std::to_string(step)),
              std::string::npos)
        << second.seen[0].message;
  }
  return resumed;
}

class SimulationCheckpoint : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(SimulationCheckpoint, ARunStoppedOnAnOldListAndResumedEndsBitForBitTheSame) {
  const CollisionSpec spec = small_spec(GetParam());
  const SimulationResult through = simulate(spec, {}, {});
  // Past the first re-sort (step 25), on a Verlet list that is not the step's own.
  const std::uint64_t step = first_step_on_an_old_list(spec, 26);
  ASSERT_LT(step, through.diagnostics.steps);
  ASSERT_GT(through.removed.size(), 0u);  // the removed set is part of the saved state
  testing::TempDir dir;
  double stopped_at_s = 0;
  const SimulationResult resumed =
      interrupted_and_resumed(spec, dir.file("run.ckpt"), step, &stopped_at_s);
  // The saved state holds some of each history: settling checks and restitution samples.
  EXPECT_GT(stopped_at_s, through.diagnostics.settling_check_interval_s);
  EXPECT_GT(through.diagnostics.restitution_history.size(), 2u);
  expect_same_result(through, resumed);
  // simulate() leaves the checkpoint for its caller.
  EXPECT_TRUE(fs::exists(dir.file("run.ckpt")));
}

INSTANTIATE_TEST_SUITE_P(Threads, SimulationCheckpoint, ::testing::Values(1u, 2u));

TEST(SimulationCheckpointAfterRemoval, ARunStoppedRightAfterARemovalResumesBitForBit) {
  // Step 1 removes the particles outside the sphere, which leaves the lists invalid (their
  // indices are stale): the saved Verlet list is the one the step statistics read next.
  const CollisionSpec spec = small_spec(1);
  const SimulationResult through = simulate(spec, {}, {});
  testing::TempDir dir;
  expect_same_result(through, interrupted_and_resumed(spec, dir.file("run.ckpt"), 1));
}

// A stop request (the atomic a signal watcher or a stopping daemon sets) checkpoints after the
// step in progress; with the stop token requested too (a daemon stopping its jobs) the run saves
// before it stops, here before its first step; both resume to the same result.
TEST(SimulationCheckpointRequest, AStopRequestSavesAfterTheStepAndATokenStopSavesFirst) {
  const CollisionSpec spec = small_spec(1);
  const SimulationResult through = simulate(spec, {}, {});
  for (const bool token_too : {false, true}) {
    testing::TempDir dir;
    const std::atomic<bool> requested{true};
    CheckpointOptions options;
    options.path = dir.file("run.ckpt");
    options.stop_requested = &requested;
    std::stop_source stop;
    if (token_too) stop.request_stop();
    try {
      simulate(spec, {}, stop.get_token(), options);
      ADD_FAILURE() << "the run did not stop";
    } catch (const Checkpointed& c) {
      EXPECT_EQ(c.step(), token_too ? 0u : 1u);
    }
    CheckpointOptions resume;
    resume.path = options.path;
    expect_same_result(through, simulate(spec, {}, {}, resume));
  }
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A refused checkpoint: the events say why, and the run starts from step 0 and completes.
void expect_refused_and_run_through(const CollisionSpec& spec, const std::string& path,
                                    const std::string& why, const SimulationResult* through) {
  Events events;
  CheckpointOptions options;
  options.path = path;
  options.on_event = events.callback();
  const SimulationResult r = simulate(spec, {}, {}, options);
  ASSERT_EQ(events.kinds(), std::vector<Kind>{Kind::refused});
  EXPECT_NE(events.seen[0].message.find(why), std::string::npos) << events.seen[0].message;
  EXPECT_NE(events.seen[0].message.find("; starting from step 0"), std::string::npos);
  if (through) expect_same_result(*through, r);
  EXPECT_GT(r.diagnostics.steps, 0u);
}

TEST(SimulationCheckpointRefusal, CorruptTruncatedAndOtherSpecCheckpointsStartOver) {
  const CollisionSpec spec = small_spec(1);
  const SimulationResult through = simulate(spec, {}, {});
  testing::TempDir dir;
  const std::string path = dir.file("run.ckpt");
  CheckpointOptions stop_at;
  stop_at.path = path;
  stop_at.stop_at_step = 30;
  EXPECT_THROW(simulate(spec, {}, {}, stop_at), Checkpointed);
  const std::string valid = read_bytes(path);

  std::string corrupt = valid;
  corrupt[corrupt.size() / 2] ^= 0x01;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << corrupt;
  expect_refused_and_run_through(spec, path, "checksum mismatch", &through);

  std::ofstream(path, std::ios::binary | std::ios::trunc) << valid.substr(0, valid.size() - 100);
  expect_refused_and_run_through(spec, path, "truncated", &through);

  std::ofstream(path, std::ios::binary | std::ios::trunc) << valid;
  CollisionSpec faster = spec;
  faster.velocity_mps = 1.25;
  expect_refused_and_run_through(
      faster, path,
      "written for another spec: velocity_mps is 1 in the checkpoint, 1.25 in this run", nullptr);
}

}  // namespace
}  // namespace fourpop
