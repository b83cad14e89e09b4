#include "fourpop/neighbour/verlet_lists.hpp"

#include <algorithm>
#include <cmath>

namespace fourpop {
namespace {

double largest(const std::vector<double>& values) {
  double max = 0;
  for (double v : values) max = std::max(max, v);
  return max;
}

}  // namespace

double VerletLists::largest_displacement(const std::vector<double>& x_,
                                         const std::vector<double>& y_,
                                         const std::vector<double>& z_,
                                         const std::vector<double>& x0_,
                                         const std::vector<double>& y0_,
                                         const std::vector<double>& z0_, int team) const {
  // Pair separations change by d_i − d_j (d the displacement since x0), and
  // |d_i − d_j| ≤ |d_i − c| + |d_j − c| for any common shift c, so 2 max |d_i − c| bounds how
  // far any pair has moved. c = the centre of the displacements' bounding box, so a body
  // translating as a whole (the projectile's approach) does not age a list by itself.
  const std::size_t n = x_.size();
  const double *x = x_.data(), *y = y_.data(), *z = z_.data();
  const double *x0 = x0_.data(), *y0 = y0_.data(), *z0 = z0_.data();
  double lx = INFINITY, ly = INFINITY, lz = INFINITY, hx = -INFINITY, hy = -INFINITY,
         hz = -INFINITY;
#pragma omp parallel for schedule(static) num_threads(team) reduction(min           \
                                                                      : lx, ly, lz) \
    reduction(max                                                                   \
              : hx, hy, hz)
  for (std::size_t i = 0; i < n; ++i) {
    lx = std::min(lx, x[i] - x0[i]), hx = std::max(hx, x[i] - x0[i]);
    ly = std::min(ly, y[i] - y0[i]), hy = std::max(hy, y[i] - y0[i]);
    lz = std::min(lz, z[i] - z0[i]), hz = std::max(hz, z[i] - z0[i]);
  }
  const double cx = 0.5 * (lx + hx), cy = 0.5 * (ly + hy), cz = 0.5 * (lz + hz);
  double max_d2 = 0;
#pragma omp parallel for schedule(static) num_threads(team) reduction(max : max_d2)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - x0[i] - cx, dy = y[i] - y0[i] - cy, dz = z[i] - z0[i] - cz;
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
  return std::sqrt(max_d2);
}

const NeighbourList& VerletLists::update(const std::vector<double>& x, const std::vector<double>& y,
                                         const std::vector<double>& z, const std::vector<double>& h,
                                         double support_factor, int team) {
  const std::size_t n = x.size();
  if (n == 0) {
    list_.offsets.assign(1, 0);
    list_.neighbours.clear();
    pruned_ = list_;
    return pruned_;
  }
  // docs/numerics.md, "Verlet list". Every pair now within 2h̄ was within 2h̄ + s at a moment
  // when no pair had moved s since. The Verlet list (skin s) is valid while that holds since
  // its build; the pruned list (skin s_p < s) while it holds since its prune, which itself
  // needs the Verlet list valid with s − s_p to spare. Rounding of the shifted differences is
  // ~1e-16 of the coordinates, far inside the margins the strict tests leave; a non-finite
  // position fails them and rebuilds.
  const bool have_list = list_valid_ && list_x_.size() == n;
  const double since_build =
      have_list ? 2 * largest_displacement(x, y, z, list_x_, list_y_, list_z_, team) : INFINITY;
  const bool have_pruned = have_list && pruned_valid_ && pruned_x_.size() == n;
  const bool pruned_outlived =
      !have_pruned ||
      !(2 * largest_displacement(x, y, z, pruned_x_, pruned_y_, pruned_z_, team) < pruned_skin_);
  if (have_list && list_uses_ > 0) pair_drift_ = since_build / double(list_uses_);
  // A new pruned list only where the recent drift lets it serve enough evaluations; else the
  // pass runs on the Verlet list itself (a fast approach).
  const bool prune_pays = pair_drift_ == 0 || pruned_skin_ > kPrunedListMinUses * pair_drift_;
  if (!(since_build < skin_) ||
      (pruned_outlived && prune_pays && !(since_build < skin_ - pruned_skin_))) {
    const double support = support_factor * largest(h);
    skin_ = kSkinFraction * support;
    pruned_skin_ = kPrunedSkinFraction * support;
    cells_.build(x, y, z, support + skin_);
    cells_.neighbours(x, y, z, h, support_factor, team, list_, skin_);
    list_x_ = x, list_y_ = y, list_z_ = z;
    list_valid_ = true;
    list_uses_ = 0;
    ++builds_;
    pruned_valid_ = false;
  }
  ++list_uses_;
  if ((!pruned_valid_ || pruned_outlived) && prune_pays) {
    prune(list_, x, y, z, h, support_factor, pruned_skin_, team, pruned_);
    pruned_x_ = x, pruned_y_ = y, pruned_z_ = z;
    pruned_valid_ = true;
  } else if (pruned_outlived) {
    pruned_valid_ = false;
  }
  return pruned_valid_ ? pruned_ : list_;
}

std::span<const std::uint32_t> VerletLists::spatial_order(const std::vector<double>& x,
                                                          const std::vector<double>& y,
                                                          const std::vector<double>& z,
                                                          double cell_size) {
  cells_.build(x, y, z, cell_size);
  return cells_.spatial_order();
}

void VerletLists::save_state(StateWriter& w) const {
  w.tag("VLST");
  w.flag(list_valid_);
  w.flag(pruned_valid_);
  w.f64(skin_);
  w.f64(pruned_skin_);
  w.u64(list_uses_);
  w.f64(pair_drift_);
  w.u64(builds_);
  for (const std::vector<double>* v : {&list_x_, &list_y_, &list_z_}) w.values(*v);
  for (const std::vector<double>* v : {&pruned_x_, &pruned_y_, &pruned_z_}) w.values(*v);
  if (!list_valid_) {
    w.values(list_.offsets);
    w.values(list_.neighbours);
  }
}

void VerletLists::restore_state(StateReader& r, const std::vector<double>& h, double support_factor,
                                int team) {
  r.expect_tag("VLST");
  list_valid_ = r.flag();
  pruned_valid_ = r.flag();
  skin_ = r.f64();
  pruned_skin_ = r.f64();
  list_uses_ = r.u64();
  pair_drift_ = r.f64();
  builds_ = r.u64();
  for (std::vector<double>* v : {&list_x_, &list_y_, &list_z_})
    r.values(*v, "the positions at the Verlet list's build");
  for (std::vector<double>* v : {&pruned_x_, &pruned_y_, &pruned_z_})
    r.values(*v, "the positions at the list's prune");
  if (pruned_valid_ && !list_valid_)
    throw CheckpointError("a pruned list is valid while its Verlet list is not");
  if (!list_valid_) {
    r.values(list_.offsets, "the Verlet list's row offsets");
    r.values(list_.neighbours, "the Verlet list's entries");
    return;
  }
  const std::size_t n = h.size();
  if (n == 0 || list_x_.size() != n || list_y_.size() != n || list_z_.size() != n)
    throw CheckpointError("the positions at the Verlet list's build do not match the particles");
  // The build of update(), on the positions it was made from.
  const double support = support_factor * largest(h);
  if (!(kSkinFraction * support == skin_ && kPrunedSkinFraction * support == pruned_skin_))
    throw CheckpointError("the Verlet list's skins do not match the particles' smoothing lengths");
  cells_.build(list_x_, list_y_, list_z_, support + skin_);
  cells_.neighbours(list_x_, list_y_, list_z_, h, support_factor, team, list_, skin_);
  if (pruned_valid_) {
    if (pruned_x_.size() != n || pruned_y_.size() != n || pruned_z_.size() != n)
      throw CheckpointError("the positions at the list's prune do not match the particles");
    prune(list_, pruned_x_, pruned_y_, pruned_z_, h, support_factor, pruned_skin_, team, pruned_);
  }
}

}  // namespace fourpop
