#pragma once
// The neighbour lists the integrator's pair pass runs on (docs/numerics.md, "Verlet list" and
// "Pruned list"): a Verlet list with a skin, rebuilt on a cell list only when some pair may have
// moved the skin since its build, and a pruned list (its entries within a thinner skin), refiltered
// from it when that skin has expired and a pruned list pays. The owner tracks the positions at
// the build and the prune and decides; KickDriftKick asks it for the list of the current state.
#include <cstdint>
#include <span>
#include <vector>

#include "fourpop/io/state_stream.hpp"
#include "fourpop/neighbour/cell_list.hpp"
#include "fourpop/neighbour/neighbour_list.hpp"

namespace fourpop {

class VerletLists {
 public:
  // The Verlet skin as a fraction of the kernel support 2 max h: the neighbour list holds pairs
  // within 2h̄ + skin and is rebuilt when some particle has moved skin/2 since the build (or the
  // set was re-sorted). 0.1 lists ~1.4× the interacting pairs (the extra ones add nothing: r < 2h̄
  // in the loops) and lets the list live ~25 steps at 1 m/s (docs/numerics.md, "Verlet list").
  static constexpr double kSkinFraction = 0.1;
  // The pruned list's skin, as the same fraction: the pair pass runs on the entries of the
  // Verlet list within 2h̄ + this skin, refiltered when some particle has moved half of it since
  // (docs/numerics.md, "Pruned list"). Fewer skin pairs per pass, at a filter over the Verlet
  // list each time the pruned list expires: worth it only when a pruned list serves at least
  // kPrunedListMinUses evaluations, as the particles' recent displacements predict.
  static constexpr double kPrunedSkinFraction = 0.015;
  static constexpr double kPrunedListMinUses = 3;

  // The list for particles at (x, y, z) with smoothing lengths h: the pruned list, or the Verlet
  // list itself where pruning does not pay, each rebuilt or kept as the displacements since its
  // build allow. Every pair within support_factor · h̄ is in it. `team` threads.
  const NeighbourList& update(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<double>& z, const std::vector<double>& h,
                              double support_factor, int team);

  // The particles' spatial (Morton) order on cells of edge `cell_size`, for a re-sort; the caller
  // then permutes the particles and calls invalidate().
  std::span<const std::uint32_t> spatial_order(const std::vector<double>& x,
                                               const std::vector<double>& y,
                                               const std::vector<double>& z, double cell_size);

  // After the particles were re-ordered: both lists hold indices, so both are rebuilt.
  void invalidate() noexcept { list_valid_ = pruned_valid_ = false; }

  const NeighbourList& verlet_list() const noexcept { return list_; }
  // Whether verlet_list() holds the current particles' indices (no re-sort or removal since the
  // last update).
  bool valid() const noexcept { return list_valid_; }
  std::uint64_t builds() const noexcept { return builds_; }
  // Evaluations served by the Verlet list since its build (1 right after a build).
  std::uint64_t uses_since_build() const noexcept { return list_uses_; }

  // The owner's state for a checkpoint: what its decisions read (validity, skins, counters, the
  // positions at the build and at the prune), not the lists themselves: restore_state rebuilds
  // them from those positions, and a build and a prune are functions of the positions, h and
  // the skins alone (rows by cell then index, any thread count), so the lists come back the same
  // bit for bit at 48 bytes per particle instead of ~530. Only a list left invalid (the particles
  // were removed after its last use) is stored as it is: verlet_list() shows it until the next
  // update, and the run's statistics read its size.
  void save_state(StateWriter& w) const;
  // `h`: the smoothing lengths of the restored particles (a valid list was built on them: h never
  // changes and a re-sort or removal invalidates the list); `support_factor` and `team` as
  // update() gets them. Throws CheckpointError when the state does not fit the particles.
  void restore_state(StateReader& r, const std::vector<double>& h, double support_factor, int team);

 private:
  // max |d_i − c| over the displacements d since (x0, y0, z0), c the centre of their bounding
  // box: twice it bounds how far any pair has moved relative to each other.
  double largest_displacement(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<double>& z, const std::vector<double>& x0,
                              const std::vector<double>& y0, const std::vector<double>& z0,
                              int team) const;

  CellList cells_;
  NeighbourList list_;
  bool list_valid_ = false;
  double skin_ = 0;
  std::vector<double> list_x_, list_y_, list_z_;  // positions at the list's build
  NeighbourList pruned_;  // the entries of list_ within 2h̄ + pruned_skin_ at the prune
  bool pruned_valid_ = false;
  double pruned_skin_ = 0;
  // Evaluations since the Verlet list's build, and the largest pair displacement per evaluation
  // over that list's life (m): what predicts a pruned list's life.
  std::uint64_t list_uses_ = 0;
  double pair_drift_ = 0;
  std::vector<double> pruned_x_, pruned_y_, pruned_z_;  // positions at the prune
  std::uint64_t builds_ = 0;
};

}  // namespace fourpop
