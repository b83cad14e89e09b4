#include "fourpop/io/snapshot.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace fourpop {
namespace {

constexpr std::string_view kFormatName = "fourpop-snapshot";
constexpr const char* kGroup = "/particles";

// Where one real array of ParticleSet (not of its material history, whose arrays name their own
// N×1 datasets: fourpop/material/material_history.hpp) lives in the file: column `column` of the
// N×`columns` dataset `dataset`.
struct StoredColumn {
  std::vector<double> ParticleSet::*member;
  const char* dataset;
  int column;
  int columns;
};

// Deviatoric stress uses XDMF's Tensor6 order (xx xy xz yy yz zz) so ParaView reads it as a
// symmetric tensor; column 5 (zz) is derived on writing and ignored on reading.
constexpr std::array<StoredColumn, 15> kStoredColumns{{
    {&ParticleSet::x, "position", 0, 3},
    {&ParticleSet::y, "position", 1, 3},
    {&ParticleSet::z, "position", 2, 3},
    {&ParticleSet::vx, "velocity", 0, 3},
    {&ParticleSet::vy, "velocity", 1, 3},
    {&ParticleSet::vz, "velocity", 2, 3},
    {&ParticleSet::mass, "mass", 0, 1},
    {&ParticleSet::density, "density", 0, 1},
    {&ParticleSet::smoothing_length, "smoothing_length", 0, 1},
    {&ParticleSet::pressure, "pressure", 0, 1},
    {&ParticleSet::sxx, "deviatoric_stress", 0, 6},
    {&ParticleSet::sxy, "deviatoric_stress", 1, 6},
    {&ParticleSet::sxz, "deviatoric_stress", 2, 6},
    {&ParticleSet::syy, "deviatoric_stress", 3, 6},
    {&ParticleSet::syz, "deviatoric_stress", 4, 6},
}};

// A new array in ParticleSet must get a place in the file, or snapshots would silently drop it.
constexpr bool every_real_array_is_stored() {
  for (auto member : kParticleRealArrays) {
    bool found = false;
    for (const auto& stored : kStoredColumns) found = found || stored.member == member;
    if (!found) return false;
  }
  return kStoredColumns.size() == kParticleRealArrays.size();
}
static_assert(every_real_array_is_stored(), "kStoredColumns must list every ParticleSet array");

// The datasets holding the set's real arrays, in file order, with their column counts (the
// material history's follow them).
std::vector<std::pair<std::string, int>> real_datasets() {
  std::vector<std::pair<std::string, int>> datasets;
  for (const auto& stored : kStoredColumns) {
    if (std::none_of(datasets.begin(), datasets.end(),
                     [&](const auto& d) { return d.first == stored.dataset; }))
      datasets.emplace_back(stored.dataset, stored.columns);
  }
  return datasets;
}

// HDF5 prints its error stack to stderr by default; a daemon wants it in the exception instead.
// The automatic printing is per-thread in a thread-safe HDF5 build (Debian's is), so silencing it
// here does not affect other threads.
class SilenceHdf5Errors {
 public:
  SilenceHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &previous_function_, &previous_data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~SilenceHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, previous_function_, previous_data_); }
  SilenceHdf5Errors(const SilenceHdf5Errors&) = delete;
  SilenceHdf5Errors& operator=(const SilenceHdf5Errors&) = delete;

 private:
  H5E_auto2_t previous_function_ = nullptr;
  void* previous_data_ = nullptr;
};

herr_t collect_error(unsigned depth, const H5E_error2_t* error, void* text) {
  auto& out = *static_cast<std::string*>(text);
  if (depth > 0) out += "; ";
  out += error->func_name ? error->func_name : "?";
  out += ": ";
  out += error->desc ? error->desc : "";
  return 0;
}

// The current thread's HDF5 error stack as one line (outermost call first), then cleared.
std::string take_hdf5_error_text() {
  std::string text;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &text);
  H5Eclear2(H5E_DEFAULT);
  return text.empty() ? std::string("no HDF5 error detail") : text;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("snapshot " + path + ": " + what + " (HDF5: " + take_hdf5_error_text() +
                           ")");
}

[[noreturn]] void fail_format(const std::string& path, const std::string& what) {
  H5Eclear2(H5E_DEFAULT);
  throw std::runtime_error("snapshot " + path + ": " + what);
}

// Owns one HDF5 identifier.
class Hid {
 public:
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  hid_t get() const { return id_; }
  void reset(hid_t id) {
    if (id_ >= 0) close_(id_);
    id_ = id;
  }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void write_attribute(hid_t location, const char* name, hid_t file_type, hid_t memory_type,
                     const void* value, const std::string& path) {
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid attribute(H5Acreate2(location, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), memory_type, value) < 0)
    fail(path, std::string("cannot write attribute ") + name);
}

void write_string_attribute(hid_t location, const char* name, std::string_view value,
                            const std::string& path) {
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), value.size());
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  const std::string buffer(value);
  write_attribute(location, name, type.get(), type.get(), buffer.data(), path);
}

void write_dataset(hid_t group, const char* name, hid_t file_type, hid_t memory_type,
                   std::size_t rows, int columns, const void* data, const std::string& path) {
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
  Hid space(H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), H5Sclose);
  Hid dataset(
      H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose);
  if (!dataset.valid()) fail(path, std::string("cannot create dataset ") + name);
  if (rows > 0 && H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(path, std::string("cannot write dataset ") + name);
}

void write_h5(const std::string& path, std::uint32_t index, double time_s,
              const ParticleSet& particles, const MaterialParameters& material) {
  const std::size_t n = particles.size();
  Hid file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) fail(path, "cannot create file");

  write_string_attribute(file.get(), "format", kFormatName, path);
  const int version = kSnapshotFormatVersion;
  write_attribute(file.get(), "format_version", H5T_STD_I32LE, H5T_NATIVE_INT, &version, path);
  write_attribute(file.get(), "time_s", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time_s, path);
  write_attribute(file.get(), "matrix_density_kgpm3", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                  &material.matrix_density_kgpm3, path);
  write_attribute(file.get(), "snapshot_index", H5T_STD_U32LE, H5T_NATIVE_UINT32, &index, path);
  const std::uint64_t count = n;
  write_attribute(file.get(), "particle_count", H5T_STD_U64LE, H5T_NATIVE_UINT64, &count, path);

  Hid group(H5Gcreate2(file.get(), kGroup, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.valid()) fail(path, "cannot create group /particles");

  std::vector<double> buffer;
  for (const auto& [name, columns] : real_datasets()) {
    buffer.assign(n * static_cast<std::size_t>(columns), 0.0);
    for (const auto& stored : kStoredColumns) {
      if (stored.dataset != name) continue;
      const auto& values = particles.*stored.member;
      for (std::size_t i = 0; i < n; ++i) buffer[i * columns + stored.column] = values[i];
    }
    // docs/model.md §2: S is traceless, S_zz = −S_xx − S_yy.
    if (name == "deviatoric_stress")
      for (std::size_t i = 0; i < n; ++i) buffer[i * 6 + 5] = -particles.sxx[i] - particles.syy[i];
    write_dataset(group.get(), name.c_str(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, columns,
                  buffer.data(), path);
  }
  for (const auto& array : RunMaterialHistory::arrays())
    write_dataset(group.get(), array.dataset, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, 1,
                  (particles.history.*array.member).data(), path);
  // φ = ρ/ρ_s (docs/model.md §5), stored for viewers; read_snapshot takes φ from density.
  buffer.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    buffer[i] = particles.density[i] / material.matrix_density_kgpm3;
  write_dataset(group.get(), "filling_factor", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, 1,
                buffer.data(), path);
  write_dataset(group.get(), "body", H5T_STD_U8LE, H5T_NATIVE_UINT8, n, 1, particles.body.data(),
                path);
  write_dataset(group.get(), "id", H5T_STD_U32LE, H5T_NATIVE_UINT32, n, 1, particles.id.data(),
                path);
  if (H5Fflush(file.get(), H5F_SCOPE_LOCAL) < 0) fail(path, "cannot flush file");
}

// The shortest decimal that reads back as the same double ("0.1", not "0.10000000000000001").
std::string shortest_decimal(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

std::string xdmf_text(const std::string& h5_name, double time_s, std::size_t n) {
  std::ostringstream xml;
  const auto data_item = [&](const std::string& dataset, int columns, const char* number_type,
                             int precision) {
    xml << "        <DataItem Dimensions=\"" << n;
    if (columns > 1) xml << ' ' << columns;
    xml << "\" NumberType=\"" << number_type << "\" Precision=\"" << precision
        << "\" Format=\"HDF\">" << h5_name << ":" << kGroup << '/' << dataset << "</DataItem>\n";
  };
  const auto attribute = [&](const std::string& name, const char* type, int columns,
                             const char* number_type = "Float", int precision = 8) {
    xml << "      <Attribute Name=\"" << name << "\" AttributeType=\"" << type
        << "\" Center=\"Node\">\n";
    data_item(name, columns, number_type, precision);
    xml << "      </Attribute>\n";
  };
  xml << "<?xml version=\"1.0\" ?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"particles\" GridType=\"Uniform\">\n"
      << "      <Time Value=\"" << shortest_decimal(time_s) << "\"/>\n"
      << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"1\"/>\n"
      << "      <Geometry GeometryType=\"XYZ\">\n";
  data_item("position", 3, "Float", 8);
  xml << "      </Geometry>\n";
  attribute("velocity", "Vector", 3);
  attribute("deviatoric_stress", "Tensor6", 6);
  for (const char* scalar : {"mass", "density", "filling_factor", "smoothing_length", "pressure"})
    attribute(scalar, "Scalar", 1);
  for (const auto& array : RunMaterialHistory::arrays()) attribute(array.dataset, "Scalar", 1);
  attribute("body", "Scalar", 1, "UChar", 1);
  attribute("id", "Scalar", 1, "UInt", 4);
  xml << "    </Grid>\n"
      << "  </Domain>\n"
      << "</Xdmf>\n";
  return xml.str();
}

void check_sizes(const ParticleSet& particles) {
  const std::size_t n = particles.size();
  bool same = true;
  for_each_array_pair(particles, particles,
                      [&same, n](const auto& a, const auto&) { same = same && a.size() == n; });
  if (!same) throw std::invalid_argument("write_snapshot: particle arrays differ in length");
}

// Moves `from` over `to` (atomic on one file system), removing `from` if that fails.
void replace_file(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code error;
  std::filesystem::rename(from, to, error);
  if (error) {
    std::filesystem::remove(from, error);
    throw std::runtime_error("snapshot " + to.string() + ": cannot rename " + from.string() + ": " +
                             error.message());
  }
}

// --- reading ---

std::vector<hsize_t> dataset_dims(hid_t dataset) {
  Hid space(H5Dget_space(dataset), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) return {};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

// Reads the N×columns (or N, for columns = 1) dataset `name` into `out`.
template <class T>
void read_dataset(hid_t group, const std::string& name, hid_t memory_type, std::size_t n,
                  int columns, std::vector<T>& out, const std::string& path) {
  if (H5Lexists(group, name.c_str(), H5P_DEFAULT) <= 0)
    fail_format(path, "missing dataset /particles/" + name);
  Hid dataset(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) fail(path, "cannot open dataset /particles/" + name);
  const auto dims = dataset_dims(dataset.get());
  const bool shape_ok =
      columns == 1 ? (dims.size() == 1 && dims[0] == n)
                   : (dims.size() == 2 && dims[0] == n && dims[1] == static_cast<hsize_t>(columns));
  if (!shape_ok)
    fail_format(path, "dataset /particles/" + name + " has the wrong shape (expected " +
                          std::to_string(n) + (columns > 1 ? "x" + std::to_string(columns) : "") +
                          ")");
  out.resize(n * static_cast<std::size_t>(columns));
  if (n > 0 && H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(path, "cannot read dataset /particles/" + name);
}

template <class T>
T read_attribute(hid_t location, const char* name, hid_t memory_type, const std::string& path) {
  if (H5Aexists(location, name) <= 0) fail_format(path, std::string("missing attribute ") + name);
  Hid attribute(H5Aopen(location, name, H5P_DEFAULT), H5Aclose);
  T value{};
  if (!attribute.valid() || H5Aread(attribute.get(), memory_type, &value) < 0)
    fail(path, std::string("cannot read attribute ") + name);
  return value;
}

std::string read_string_attribute(hid_t location, const char* name, const std::string& path) {
  if (H5Aexists(location, name) <= 0) return {};
  Hid attribute(H5Aopen(location, name, H5P_DEFAULT), H5Aclose);
  Hid type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0) return {};
  const std::size_t size = H5Tget_size(type.get());
  // One byte more than stored: the null-terminated memory type needs room for the terminator.
  Hid memory_type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(memory_type.get(), size + 1);
  H5Tset_strpad(memory_type.get(), H5T_STR_NULLTERM);
  std::string value(size + 1, '\0');
  if (H5Aread(attribute.get(), memory_type.get(), value.data()) < 0)
    fail(path, std::string("cannot read attribute ") + name);
  value.erase(std::find(value.begin(), value.end(), '\0'), value.end());
  return value;
}

// Opens a snapshot file and its /particles group for reading.
struct OpenParticles {
  Hid file{-1, H5Fclose};
  Hid group{-1, H5Gclose};
};
std::unique_ptr<OpenParticles> open_particles(const std::string& h5_path) {
  if (!std::filesystem::exists(h5_path))
    throw std::runtime_error("snapshot " + h5_path + ": no such file");
  if (H5Fis_hdf5(h5_path.c_str()) <= 0) fail_format(h5_path, "not an HDF5 file");
  auto open = std::make_unique<OpenParticles>();
  open->file.reset(H5Fopen(h5_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!open->file.valid()) fail(h5_path, "cannot open file");
  if (H5Lexists(open->file.get(), kGroup, H5P_DEFAULT) <= 0)
    fail_format(h5_path, "missing group /particles");
  open->group.reset(H5Gopen2(open->file.get(), kGroup, H5P_DEFAULT));
  if (!open->group.valid()) fail(h5_path, "cannot open group /particles");
  return open;
}

herr_t collect_link_name(hid_t, const char* name, const H5L_info_t*, void* names) {
  static_cast<std::vector<std::string>*>(names)->emplace_back(name);
  return 0;
}

}  // namespace

std::string snapshot_path(const std::string& directory, std::uint32_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "snapshot_%04u.h5", static_cast<unsigned>(index));
  return (std::filesystem::path(directory) / name).string();
}

void write_snapshot(const std::string& directory, std::uint32_t index, double time_s,
                    const ParticleSet& particles, const MaterialParameters& material) {
  check_sizes(particles);
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error || !std::filesystem::is_directory(directory))
    throw std::runtime_error("snapshot directory " + directory + ": cannot create it" +
                             (error ? ": " + error.message() : ": not a directory"));

  const std::filesystem::path h5_path = snapshot_path(directory, index);
  std::filesystem::path xmf_path = h5_path;
  xmf_path.replace_extension(".xmf");
  const std::filesystem::path h5_partial = h5_path.string() + ".partial";
  const std::filesystem::path xmf_partial = xmf_path.string() + ".partial";

  {
    SilenceHdf5Errors silence;
    try {
      write_h5(h5_partial.string(), index, time_s, particles, material);
    } catch (...) {
      std::filesystem::remove(h5_partial, error);
      throw;
    }
  }
  {
    std::ofstream xmf(xmf_partial, std::ios::trunc);
    xmf << xdmf_text(h5_path.filename().string(), time_s, particles.size());
    xmf.close();
    if (!xmf) {
      std::filesystem::remove(xmf_partial, error);
      std::filesystem::remove(h5_partial, error);
      throw std::runtime_error("snapshot " + xmf_path.string() + ": cannot write the XDMF file");
    }
  }
  // The .h5 first, so a .xmf never names a file that is not there yet.
  replace_file(h5_partial, h5_path);
  replace_file(xmf_partial, xmf_path);
}

Snapshot read_snapshot(const std::string& h5_path) {
  SilenceHdf5Errors silence;
  const auto open = open_particles(h5_path);
  const hid_t file = open->file.get();
  const std::string format = read_string_attribute(file, "format", h5_path);
  if (format != kFormatName) fail_format(h5_path, "not a fourpop snapshot (no format attribute)");
  const int version = read_attribute<int>(file, "format_version", H5T_NATIVE_INT, h5_path);
  if (version != kSnapshotFormatVersion)
    fail_format(h5_path, "format version " + std::to_string(version) + " (this build reads " +
                             std::to_string(kSnapshotFormatVersion) + ")");

  Snapshot snapshot;
  snapshot.time_s = read_attribute<double>(file, "time_s", H5T_NATIVE_DOUBLE, h5_path);
  snapshot.matrix_density_kgpm3 =
      read_attribute<double>(file, "matrix_density_kgpm3", H5T_NATIVE_DOUBLE, h5_path);
  const auto n = static_cast<std::size_t>(
      read_attribute<std::uint64_t>(file, "particle_count", H5T_NATIVE_UINT64, h5_path));

  const hid_t group = open->group.get();

  ParticleSet& particles = snapshot.particles;
  particles.resize(n);
  std::vector<double> buffer;
  for (const auto& [name, columns] : real_datasets()) {
    read_dataset(group, name, H5T_NATIVE_DOUBLE, n, columns, buffer, h5_path);
    for (const auto& stored : kStoredColumns) {
      if (stored.dataset != name) continue;
      auto& values = particles.*stored.member;
      for (std::size_t i = 0; i < n; ++i) values[i] = buffer[i * columns + stored.column];
    }
  }
  for (const auto& array : RunMaterialHistory::arrays()) {
    // An array added after the model's first snapshots reads as 0 (resize's value) from older
    // files, where the model says so.
    if (array.absent_reads_as_zero && H5Lexists(group, array.dataset, H5P_DEFAULT) <= 0) continue;
    read_dataset(group, array.dataset, H5T_NATIVE_DOUBLE, n, 1, particles.history.*array.member,
                 h5_path);
  }
  read_dataset(group, "body", H5T_NATIVE_UINT8, n, 1, particles.body, h5_path);
  read_dataset(group, "id", H5T_NATIVE_UINT32, n, 1, particles.id, h5_path);
  return snapshot;
}

std::vector<SnapshotDataset> list_snapshot_datasets(const std::string& h5_path) {
  SilenceHdf5Errors silence;
  const auto open = open_particles(h5_path);
  std::vector<std::string> names;
  if (H5Literate(open->group.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_link_name,
                 &names) < 0)
    fail(h5_path, "cannot list /particles");
  std::vector<SnapshotDataset> datasets;
  for (const auto& name : names) {
    Hid dataset(H5Dopen2(open->group.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) continue;  // not a dataset (a subgroup): not part of the format
    SnapshotDataset entry{name, {}};
    for (hsize_t d : dataset_dims(dataset.get())) entry.dims.push_back(d);
    datasets.push_back(std::move(entry));
  }
  return datasets;
}

std::vector<double> read_snapshot_dataset(const std::string& h5_path, const std::string& name) {
  SilenceHdf5Errors silence;
  const auto open = open_particles(h5_path);
  if (H5Lexists(open->group.get(), name.c_str(), H5P_DEFAULT) <= 0)
    fail_format(h5_path, "missing dataset /particles/" + name);
  Hid dataset(H5Dopen2(open->group.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) fail(h5_path, "cannot open dataset /particles/" + name);
  std::size_t count = 1;
  for (hsize_t d : dataset_dims(dataset.get())) count *= static_cast<std::size_t>(d);
  std::vector<double> values(count);
  if (count > 0 &&
      H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    fail(h5_path, "cannot read dataset /particles/" + name);
  return values;
}

}  // namespace fourpop
