#pragma once
// Snapshots of the particle state: one HDF5 file per output time plus an XDMF sidecar, so the
// state can be restarted or analysed later (read_snapshot) and opened in ParaView (the .xmf).
//
// File layout (all datasets in the group /particles, N = particle count, SI units):
//   position N×3, velocity N×3                      f64, m and m/s
//   mass, density, filling_factor, smoothing_length f64, kg, kg/m³, 1, m (h = half the support)
//   pressure                                        f64, Pa
//   deviatoric_stress N×6                           f64, Pa, XDMF Tensor6 order xx xy xz yy yz zz
//                                                   (zz = −xx − yy: the stress is traceless)
//   the material history                            f64, N×1 per array, named by the run's model
//                                                   (RunMaterialHistory::arrays(), e.g.
//                                                   material/sirono_porosity_history.hpp)
//   body u8 (BodyId), id u32 (index at creation)
// Root attributes: time_s, matrix_density_kgpm3, snapshot_index, particle_count,
// format ("fourpop-snapshot"), format_version.
#include <cstdint>
#include <string>
#include <vector>

#include "fourpop/material/material_parameters.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

inline constexpr int kSnapshotFormatVersion = 1;

// "<directory>/snapshot_0007.h5" for index 7 (at least four digits).
std::string snapshot_path(const std::string& directory, std::uint32_t index);

// Writes <directory>/snapshot_<index, 4 digits>.h5 and a matching .xmf XDMF sidecar (ParaView
// opens the .xmf): positions (N×3), velocity (N×3), mass, filling_factor, pressure, deviatoric
// stress (N×6), body id, particle id, time attribute, and every other per-particle array so
// read_snapshot restores the set exactly. Creates the directory if needed. Each file is written
// under a temporary name and renamed, so a reader never sees half a snapshot.
// Throws std::runtime_error with the path and HDF5 failure on error.
void write_snapshot(const std::string& directory, std::uint32_t index, double time_s,
                    const ParticleSet& particles, const MaterialParameters& material);

struct Snapshot {
  ParticleSet particles;
  double time_s = 0;
  double matrix_density_kgpm3 = 0;
};

// Reads a file written by write_snapshot. Throws std::runtime_error naming the path and what is
// missing or malformed (absent file, not HDF5, missing dataset, wrong shape or version).
Snapshot read_snapshot(const std::string& h5_path);

// One dataset of /particles as stored: its name and dimensions (N, or N×columns).
struct SnapshotDataset {
  std::string name;
  std::vector<std::uint64_t> dims;
};

// The datasets in /particles, in name order (for tools and for checking the XDMF sidecar).
std::vector<SnapshotDataset> list_snapshot_datasets(const std::string& h5_path);

// A dataset of /particles converted to double, row-major (derived ones such as filling_factor
// included). Throws std::runtime_error naming the path and dataset if absent.
std::vector<double> read_snapshot_dataset(const std::string& h5_path, const std::string& name);

}  // namespace fourpop
