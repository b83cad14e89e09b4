// fourpop report on a synthetic sweep (client/src/report/): every figure is a PNG of the stated
// size with drawn content (read back with Cairo), and the CSV behind each holds the exact values;
// a power-law population gets its cumulative distribution; an unknown parameter is refused.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "exit_codes.hpp"
#include "report/report.hpp"
#include "support/temp_dir.hpp"

namespace fourpop::client {
namespace {

namespace fs = std::filesystem;

v1::Outcome point(double v, v1::BroadClass broad, bool settled, const std::string& id) {
  v1::Outcome o;
  o.set_job_id(id);
  o.mutable_spec()->set_velocity_mps(v);
  o.mutable_initial()->set_target_mass_kg(3.0);
  o.mutable_initial()->set_projectile_mass_kg(1.0);
  const double m1 = broad == v1::FRAGMENTATION ? 1.0 : 4.0;
  o.mutable_largest()->set_mass_kg(m1);
  o.mutable_largest()->set_filling_factor_mean(0.35 + 0.01 * v);
  o.mutable_largest()->set_translational_energy_j(0.01 * v);
  o.mutable_largest()->set_vibrational_energy_j(1e-4 * v);
  o.mutable_energy()->set_initial_j(v * v);
  o.mutable_energy()->set_dissipated_j(0.9 * v * v);
  if (broad == v1::FRAGMENTATION) {
    o.mutable_second()->set_mass_kg(0.5);
    o.mutable_second()->set_filling_factor_mean(0.44);
    o.mutable_power_law()->set_mass_kg(2.0);
    o.mutable_power_law()->set_filling_factor_mean(0.47);
    o.mutable_sub_resolution()->set_mass_kg(0.5);
    auto* fit = o.mutable_power_law_fit();
    for (double m : {0.8, 0.5, 0.3, 0.2, 0.1, 0.05, 0.05}) fit->add_fragment_masses_kg(m);
    fit->set_valid(true);
    fit->set_kappa(0.7);
    fit->set_mu_pw(0.4);
  }
  o.mutable_classification()->set_broad(broad);
  o.set_settled(settled);
  return o;
}

std::vector<v1::Outcome> sweep() {
  return {point(20, v1::FRAGMENTATION, true, "f20"), point(1, v1::STICKING, false, "s1"),
          point(5, v1::STICKING, true, "s5"), point(12, v1::FRAGMENTATION, true, "f12")};
}

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

// Width, height and the number of distinct colours of a PNG, read back with Cairo.
struct Image {
  int width = 0, height = 0;
  std::size_t colours = 0;
  double non_white = 0;  // fraction of pixels
};

Image read_png(const fs::path& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Image image;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    image.width = cairo_image_surface_get_width(s);
    image.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    std::set<std::uint32_t> colours;
    std::size_t non_white = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        std::uint32_t pixel;
        std::memcpy(&pixel, data + y * stride + 4 * x, 4);
        pixel &= 0xffffff;
        colours.insert(pixel);
        non_white += pixel != 0xffffff;
      }
    image.colours = colours.size();
    image.non_white = double(non_white) / (double(image.width) * image.height);
  }
  cairo_surface_destroy(s);
  return image;
}

TEST(Report, EveryFigureIsDrawnAndItsCsvHoldsTheExactValues) {
  testing::TempDir dir;
  const auto outcomes = sweep();
  const auto written = report::write_report(outcomes, "velocity_mps", dir.path().string());
  const std::set<std::string> files(written.begin(), written.end());
  for (const char* name :
       {"populations.png", "populations.csv", "filling_factors.png", "filling_factors.csv",
        "energy_dissipated.png", "energies.csv", "energy_translational.png",
        "energy_vibrational.png", "power_law_f12.png", "power_law_f12.csv", "power_law_f20.png"}) {
    EXPECT_TRUE(files.contains((dir.path() / name).string())) << name;
  }
  // No rotation anywhere, so no rotational figure (its CSV columns are zeros).
  EXPECT_FALSE(fs::exists(dir.path() / "energy_rotational.png"));
  for (const std::string& path : written)
    if (fs::path(path).extension() == ".png") {
      const Image image = read_png(path);
      EXPECT_EQ(image.width, 960) << path;
      EXPECT_EQ(image.height, 640) << path;
      // Axes, text (anti-aliased: many greys) and coloured series: far from blank.
      EXPECT_GT(image.colours, 50u) << path;
      EXPECT_GT(image.non_white, 0.01) << path;
      EXPECT_LT(image.non_white, 0.6) << path;
    }

  // Sorted by velocity; fractions of the total 4 kg, exactly as computed.
  const auto populations = read_csv(dir.path() / "populations.csv");
  ASSERT_EQ(populations.size(), 5u);
  EXPECT_EQ(populations[0][0], "job_id");
  EXPECT_EQ(populations[0][4], "largest_mass_fraction");
  EXPECT_EQ(populations[1][0], "s1");
  EXPECT_EQ(populations[1][2], "false");  // not settled
  EXPECT_EQ(std::stod(populations[1][4]), 1.0);
  EXPECT_EQ(populations[3][0], "f12");
  EXPECT_EQ(std::stod(populations[3][4]), 0.25);
  EXPECT_EQ(std::stod(populations[3][6]), 0.5);
  const auto phi = read_csv(dir.path() / "filling_factors.csv");
  EXPECT_EQ(std::stod(phi[2][4]), 0.35 + 0.01 * 5);
  EXPECT_EQ(phi[2][5], "");  // no second fragment at 5 m/s
  EXPECT_EQ(std::stod(phi[3][6]), 0.47);
  const auto energies = read_csv(dir.path() / "energies.csv");
  EXPECT_EQ(energies[0][4], "dissipated_fraction");
  EXPECT_EQ(std::stod(energies[4][4]), 0.9 * 20 * 20 / (20.0 * 20));
  EXPECT_EQ(std::stod(energies[4][5]), 0.01 * 20 / (20.0 * 20));  // largest translational

  // m_cum at each distinct mass: the mass in strictly lighter fragments over m_pw = 2 kg.
  const auto cumulative = read_csv(dir.path() / "power_law_f12.csv");
  ASSERT_EQ(cumulative.size(), 7u);  // header + 6 distinct masses
  EXPECT_EQ(std::stod(cumulative[1][0]), 0.05);
  EXPECT_EQ(std::stod(cumulative[1][2]), 0.0);
  EXPECT_EQ(std::stod(cumulative[2][0]), 0.1);
  EXPECT_EQ(std::stod(cumulative[2][2]), 0.1 / 2.0);
  EXPECT_NEAR(std::stod(cumulative[6][3]), std::pow(0.4 / 0.4, 0.7), 1e-15);  // the fit at μ_pw
}

TEST(Report, AnUnknownParameterOrNoOutcomeIsRefused) {
  testing::TempDir dir;
  try {
    report::write_report(sweep(), "kappa", dir.path().string());
    FAIL() << "kappa was accepted as a swept parameter";
  } catch (const CommandError& e) {
    EXPECT_NE(std::string(e.what()).find("velocity_mps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(report::write_report({}, "velocity_mps", dir.path().string()), CommandError);
}

}  // namespace
}  // namespace fourpop::client
