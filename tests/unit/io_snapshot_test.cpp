// Snapshot I/O: exact round trip of the whole particle state, a consistent XDMF sidecar, and
// clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "fourpop/io/snapshot.hpp"
#include "support/temp_dir.hpp"

namespace fourpop {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test (not yet created), removed afterwards with its temporary parent.
class SnapshotTest : public ::testing::Test {
 protected:
  testing::TempDir temp_;
  fs::path directory_ = temp_.path() / "snapshots";
};

// Every array filled with distinct values spanning many magnitudes and both signs, so a swapped
// column, a lost array or a float narrowing shows up.
ParticleSet random_particles(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  ParticleSet particles;
  particles.resize(n);
  for_each_real_array_pair(particles, particles, [&](auto& array, const auto&) {
    for (auto& value : array) value = std::ldexp(mantissa(random), exponent(random) / 10);
  });
  particles.x[0] = std::numeric_limits<double>::denorm_min();
  particles.vy[0] = -0.0;
  std::uniform_int_distribution<std::uint32_t> id(0, std::numeric_limits<std::uint32_t>::max());
  for (std::size_t i = 0; i < n; ++i) {
    particles.body[i] = static_cast<std::uint8_t>(random() % 2);
    particles.id[i] = id(random);
  }
  return particles;
}

// Bitwise equality, so −0.0 and denormals must survive too.
void expect_bitwise_equal(const std::vector<double>& expected, const std::vector<double>& actual,
                          const std::string& what) {
  ASSERT_EQ(expected.size(), actual.size()) << what;
  for (std::size_t i = 0; i < expected.size(); ++i)
    ASSERT_EQ(std::memcmp(&expected[i], &actual[i], sizeof(double)), 0)
        << what << "[" << i << "]: " << expected[i] << " vs " << actual[i];
}

TEST_F(SnapshotTest, RoundTripsEveryArrayExactly) {
  const ParticleSet written = random_particles(1031, 7);
  MaterialParameters material;
  material.matrix_density_kgpm3 = 2123.5;
  const double time_s = 0.1234567890123;
  write_snapshot(directory_.string(), 7, time_s, written, material);

  const fs::path h5 = directory_ / "snapshot_0007.h5";
  ASSERT_TRUE(fs::exists(h5));
  EXPECT_TRUE(fs::exists(directory_ / "snapshot_0007.xmf"));
  EXPECT_FALSE(fs::exists(directory_ / "snapshot_0007.h5.partial"));
  EXPECT_EQ(snapshot_path(directory_.string(), 7), h5.string());

  const Snapshot read = read_snapshot(h5.string());
  EXPECT_EQ(read.time_s, time_s);
  EXPECT_EQ(read.matrix_density_kgpm3, 2123.5);
  ASSERT_EQ(read.particles.size(), written.size());
  std::size_t k = 0;  // the set's arrays, then the material history's
  for_each_real_array_pair(written, read.particles, [&k](const auto& a, const auto& b) {
    expect_bitwise_equal(a, b, "real array " + std::to_string(k++));
  });
  EXPECT_EQ(read.particles.body, written.body);
  EXPECT_EQ(read.particles.id, written.id);
}

TEST_F(SnapshotTest, DerivedDatasetsFollowTheModel) {
  ParticleSet particles = random_particles(50, 11);
  MaterialParameters material;  // ρ_s = 2000 kg/m³
  for (std::size_t i = 0; i < particles.size(); ++i) particles.density[i] = 700.0 + i;
  write_snapshot(directory_.string(), 0, 0.0, particles, material);
  const std::string h5 = snapshot_path(directory_.string(), 0);

  // φ = ρ/ρ_s (docs/model.md §5); a single division, so exact.
  const auto phi = read_snapshot_dataset(h5, "filling_factor");
  ASSERT_EQ(phi.size(), particles.size());
  for (std::size_t i = 0; i < phi.size(); ++i) EXPECT_EQ(phi[i], (700.0 + i) / 2000.0);

  // Tensor6 order xx xy xz yy yz zz, with S_zz = −S_xx − S_yy (traceless, docs/model.md §2).
  const auto stress = read_snapshot_dataset(h5, "deviatoric_stress");
  ASSERT_EQ(stress.size(), 6 * particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    EXPECT_EQ(stress[6 * i + 0], particles.sxx[i]);
    EXPECT_EQ(stress[6 * i + 1], particles.sxy[i]);
    EXPECT_EQ(stress[6 * i + 2], particles.sxz[i]);
    EXPECT_EQ(stress[6 * i + 3], particles.syy[i]);
    EXPECT_EQ(stress[6 * i + 4], particles.syz[i]);
    EXPECT_EQ(stress[6 * i + 5], -particles.sxx[i] - particles.syy[i]);
  }
}

TEST_F(SnapshotTest, EmptySetRoundTrips) {
  write_snapshot(directory_.string(), 12345, 2.5, ParticleSet{}, MaterialParameters{});
  const Snapshot read = read_snapshot((directory_ / "snapshot_12345.h5").string());
  EXPECT_EQ(read.particles.size(), 0u);
  EXPECT_EQ(read.time_s, 2.5);
}

TEST_F(SnapshotTest, XdmfReferencesExistingDatasetsWithTheirDimensions) {
  const std::size_t n = 333;
  write_snapshot(directory_.string(), 3, 0.25, random_particles(n, 3), MaterialParameters{});
  std::ifstream in(directory_ / "snapshot_0003.xmf");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();

  std::map<std::string, std::vector<std::uint64_t>> stored;
  for (const auto& dataset : list_snapshot_datasets((directory_ / "snapshot_0003.h5").string()))
    stored[dataset.name] = dataset.dims;

  const std::regex item(
      R"re(<DataItem Dimensions="([0-9 ]+)"[^>]*Format="HDF">([^:<]+):/particles/([a-z_]+)</DataItem>)re");
  std::set<std::string> referenced;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator();
       ++it) {
    const std::string file = (*it)[2], name = (*it)[3];
    EXPECT_EQ(file, "snapshot_0003.h5") << "the sidecar names its file relative to itself";
    ASSERT_TRUE(stored.count(name)) << "XDMF references missing dataset " << name;
    std::vector<std::uint64_t> dims;
    std::istringstream dimensions((*it)[1].str());
    for (std::uint64_t d; dimensions >> d;) dims.push_back(d);
    EXPECT_EQ(dims, stored[name]) << name;
    EXPECT_EQ(dims.at(0), n) << name;
    referenced.insert(name);
  }
  // Every stored dataset is visible in ParaView.
  for (const auto& [name, dims] : stored) EXPECT_TRUE(referenced.count(name)) << name;
  for (const char* required : {"position", "velocity", "mass", "filling_factor", "pressure",
                               "deviatoric_stress", "body", "id"})
    EXPECT_TRUE(referenced.count(required)) << required;
  EXPECT_EQ(stored["position"], (std::vector<std::uint64_t>{n, 3}));
  EXPECT_EQ(stored["deviatoric_stress"], (std::vector<std::uint64_t>{n, 6}));
  EXPECT_NE(xml.find("NumberOfElements=\"333\""), std::string::npos);
  EXPECT_NE(xml.find("<Time Value=\"0.25\"/>"), std::string::npos);
}

TEST_F(SnapshotTest, UnwritableDirectoryNamesThePath) {
  fs::create_directories(directory_);
  const fs::path blocker = directory_ / "a-file";
  std::ofstream(blocker) << "not a directory";
  const std::string target = (blocker / "snapshots").string();
  try {
    write_snapshot(target, 1, 0.0, random_particles(4, 1), MaterialParameters{});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(target), std::string::npos) << error.what();
  }
}

TEST_F(SnapshotTest, ReadErrorsNameThePathAndTheProblem) {
  const std::string missing = (directory_ / "snapshot_0001.h5").string();
  try {
    read_snapshot(missing);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(missing), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("no such file"), std::string::npos) << error.what();
  }
  fs::create_directories(directory_);
  const std::string text_file = (directory_ / "fake.h5").string();
  std::ofstream(text_file) << "plain text, not HDF5";
  try {
    read_snapshot(text_file);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("not an HDF5 file"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(read_snapshot_dataset(text_file, "mass"), std::runtime_error);
  write_snapshot(directory_.string(), 2, 0.0, random_particles(4, 2), MaterialParameters{});
  try {
    read_snapshot_dataset(snapshot_path(directory_.string(), 2), "no_such_dataset");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/particles/no_such_dataset"), std::string::npos)
        << error.what();
  }
}

// Several simulations run in one process (docs/design.md §7), so concurrent snapshots must neither
// crash nor mix up their files.
TEST_F(SnapshotTest, ConcurrentWritersAndReadersKeepTheirOwnFiles) {
  constexpr int kThreads = 4;
  std::vector<std::thread> threads;
  std::vector<int> failures(kThreads, 0);
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      const std::string directory = (directory_ / ("job" + std::to_string(t))).string();
      for (std::uint32_t index = 0; index < 3; ++index) {
        const ParticleSet written = random_particles(200 + 10 * t, 100 * t + index);
        write_snapshot(directory, index, t + 0.5 * index, written, MaterialParameters{});
        const Snapshot read = read_snapshot(snapshot_path(directory, index));
        if (read.particles.x != written.x || read.particles.id != written.id ||
            read.time_s != t + 0.5 * index)
          ++failures[t];
      }
    });
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(failures[t], 0) << "thread " << t;
}

TEST_F(SnapshotTest, RefusesArraysOfDifferentLengths) {
  ParticleSet particles = random_particles(10, 5);
  particles.pressure.pop_back();
  EXPECT_THROW(write_snapshot(directory_.string(), 0, 0.0, particles, MaterialParameters{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace fourpop
