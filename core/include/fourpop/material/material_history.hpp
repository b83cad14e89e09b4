#pragma once
// How a material model declares its per-particle history (docs/design.md §7, "The material
// seam"): a structure-of-arrays type H, one std::vector<double> per history quantity, whose static
// H::arrays() lists every array with the name of its snapshot dataset. The particle set holds the
// registered model's H (fourpop/material/registered_material_history.hpp) and walks this list in
// its whole-state operations (resize, append, permute: fourpop/sph/particles.hpp), as do the
// checkpoint (core/src/io/state_stream.cpp) and the snapshot (core/src/io/snapshot.cpp), so none
// of them names a model's field.
#include <concepts>
#include <cstddef>
#include <vector>

namespace fourpop {

// One history array of H: where it lives, the HDF5 dataset (N×1, f64) that stores it in
// snapshots, and whether a snapshot without that dataset reads it as 0 (an array added after
// snapshots of the model were first written).
template <class H>
struct HistoryArray {
  std::vector<double> H::*member;
  const char* dataset;
  bool absent_reads_as_zero = false;
};

template <class H>
concept MaterialHistory = requires {
  { H::arrays().size() } -> std::convertible_to<std::size_t>;
  { H::arrays()[0] } -> std::convertible_to<HistoryArray<H>>;
};

}  // namespace fourpop
