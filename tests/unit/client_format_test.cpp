// How the CLI prints outcomes and jobs: the four-population table, flat CSV rows whose numbers
// read back exactly, JSON field names, progress bars.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fourpop/api/coag_columns.hpp"
#include "job_format.hpp"
#include "outcome_format.hpp"
#include "output.hpp"

namespace fourpop::client {
namespace {

void fill(v1::Population& p, double mass, std::uint64_t particles, std::uint64_t fragments) {
  p.set_mass_kg(mass);
  p.set_particles(particles);
  p.set_fragments(fragments);
  p.set_filling_factor_mean(0.41);
  p.set_filling_factor_min(0.35);
  p.set_filling_factor_max(0.52);
  p.set_translational_energy_j(1.25e-3);
  p.set_rotational_energy_j(2.5e-5);
  p.set_vibrational_energy_j(7.0e-6);
  p.set_speed_mps(0.125);
  p.set_radius_m(0.0912);
  p.set_projectile_fraction(0.0421);
}

v1::Outcome synthetic_outcome() {
  v1::Outcome o;
  o.set_job_id("job-7");
  auto* s = o.mutable_spec();
  s->mutable_target()->set_radius_m(0.1);
  s->mutable_target()->set_filling_factor(0.35);
  s->mutable_projectile()->set_radius_m(0.06);
  s->mutable_projectile()->set_filling_factor(0.35);
  s->set_velocity_mps(17.5);
  s->set_lattice_spacing_m(0.0026);
  s->set_end_time_s(0.8);
  s->mutable_material()->set_preset("sio2-geretshauser2010, \"quoted\"");
  fill(*o.mutable_largest(), 2.93, 238200, 1);
  fill(*o.mutable_second(), 0.1 + 0.2, 1200, 1);  // 0.30000000000000004: needs 17 digits
  fill(*o.mutable_power_law(), 0.21, 5100, 37);
  fill(*o.mutable_sub_resolution(), 0.012, 900, 900);
  o.mutable_power_law_fit()->set_kappa(1.0 / 3.0);
  o.mutable_power_law_fit()->set_mu_pw(0.2);
  o.mutable_power_law_fit()->set_valid(true);
  o.mutable_power_law_fit()->set_fit_points(30);
  o.mutable_classification()->set_broad(v1::FRAGMENTATION);
  o.mutable_classification()->set_guttler(v1::F2);
  o.mutable_classification()->set_reason("m1 < m_t, debris present");
  o.mutable_energy()->set_initial_j(12.5);
  o.mutable_energy()->set_final_j(2.5);
  o.mutable_energy()->set_dissipated_j(10.0);
  o.mutable_diagnostics()->set_steps(4321);
  return o;
}

std::vector<std::string> split_csv_simple(const std::string& line) {
  // Enough for rows whose only quoted cell has no embedded newline.
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        cell += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        cell += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

TEST(ClientFormat, NumbersReadableAndExact) {
  EXPECT_EQ(readable(2.93), "2.93");
  EXPECT_EQ(readable(1.0 / 3.0), "0.333333");
  EXPECT_EQ(readable(238200.0), "238200");
  EXPECT_EQ(readable(1.25e-7), "1.25e-07");
  for (double value : {0.1 + 0.2, 1.0 / 3.0, 2.93, 1e-300, 6.02214076e23, 0.0, -17.5})
    EXPECT_EQ(std::stod(exact(value)), value) << exact(value);
  EXPECT_EQ(exact(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(exact(17.5), "17.5");
}

TEST(ClientFormat, CsvCellsQuoteOnlyWhenNeeded) {
  EXPECT_EQ(csv_cell("plain"), "plain");
  EXPECT_EQ(csv_cell("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_cell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_cell("two\nlines"), "\"two\nlines\"");
}

TEST(ClientFormat, OutcomeTableHasTheFourPopulationsAndTheClass) {
  std::ostringstream out;
  print_outcome_table(out, synthetic_outcome());
  const std::string text = out.str();
  std::istringstream lines(text);
  std::string line;
  std::vector<std::string> population_rows;
  std::string header;
  while (std::getline(lines, line)) {
    if (line.rfind("population", 0) == 0) header = line;
    for (const char* name : {"largest ", "second ", "power_law ", "sub_resolution "})
      if (line.rfind(name, 0) == 0) population_rows.push_back(line);
  }
  ASSERT_EQ(population_rows.size(), 4u) << text;
  for (const char* column :
       {"mass kg", "particles", "fragments", "φ mean", "φ min", "φ max", "E_trans J", "E_rot J",
        "E_vib J", "speed m/s", "radius m", "proj. frac"})
    EXPECT_NE(header.find(column), std::string::npos) << column;
  EXPECT_NE(population_rows[0].find("2.93"), std::string::npos);
  EXPECT_NE(population_rows[0].find("238200"), std::string::npos);
  EXPECT_NE(population_rows[2].find(" 37 "), std::string::npos);  // power-law fragments
  EXPECT_NE(population_rows[3].find("0.0421"), std::string::npos);
  // Columns line up: every population row is as wide as the header (display columns).
  for (const auto& row : population_rows) EXPECT_EQ(display_width(row), display_width(header));
  EXPECT_NE(text.find("broad:   FRAGMENTATION"), std::string::npos) << text;
  EXPECT_NE(text.find("Güttler: F2"), std::string::npos);
  EXPECT_NE(text.find("m1 < m_t, debris present"), std::string::npos);
  EXPECT_NE(text.find("κ = 0.333333"), std::string::npos);
  EXPECT_NE(text.find("centre of mass"), std::string::npos);
  EXPECT_NE(text.find("job-7"), std::string::npos);
}

TEST(ClientFormat, OutcomeCsvRowMatchesHeaderAndReadsBackExactly) {
  std::ostringstream out;
  print_outcome(out, synthetic_outcome(), Format::csv);
  std::istringstream lines(out.str());
  std::string header_line, row_line;
  ASSERT_TRUE(std::getline(lines, header_line));
  ASSERT_TRUE(std::getline(lines, row_line));
  const auto header = split_csv_simple(header_line);
  const auto row = split_csv_simple(row_line);
  ASSERT_EQ(header.size(), row.size());
  ASSERT_EQ(header, outcome_csv_header());
  auto cell = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return row[i];
    ADD_FAILURE() << "no column " << name;
    return std::string();
  };
  EXPECT_EQ(cell("job_id"), "job-7");
  EXPECT_EQ(std::stod(cell("velocity_mps")), 17.5);
  EXPECT_EQ(std::stod(cell("second_mass_kg")), 0.1 + 0.2);
  EXPECT_EQ(std::stod(cell("kappa")), 1.0 / 3.0);
  EXPECT_EQ(cell("largest_particles"), "238200");
  EXPECT_EQ(cell("power_law_fragments"), "37");
  EXPECT_EQ(cell("broad"), "FRAGMENTATION");
  EXPECT_EQ(cell("guttler"), "F2");
  EXPECT_EQ(cell("material_preset"), "sio2-geretshauser2010, \"quoted\"");
  EXPECT_EQ(cell("steps"), "4321");
}

TEST(ClientFormat, JobRowsAndProgress) {
  v1::Job job;
  job.set_id("job-9");
  job.set_state(v1::RUNNING);
  job.mutable_spec()->set_velocity_mps(5);
  auto* p = job.mutable_progress();
  p->set_simulated_time_s(0.36);
  p->set_end_time_s(0.8);
  p->set_fraction(0.45);
  p->set_step(1234);
  p->set_particles(289680);
  p->set_eta_s(123);
  const std::string bar = progress_bar(*p, 20);
  EXPECT_EQ(bar.substr(0, 22), "[=========>          ]");
  EXPECT_NE(bar.find("45.0%"), std::string::npos) << bar;
  EXPECT_NE(bar.find("t 0.36/0.8 s"), std::string::npos) << bar;
  EXPECT_NE(bar.find("step 1234"), std::string::npos);
  EXPECT_NE(bar.find("289680 particles"), std::string::npos);
  EXPECT_NE(bar.find("ETA 2m03s"), std::string::npos) << bar;
  const std::string line = progress_line(job);
  EXPECT_EQ(line, "job job-9 RUNNING 45.0% t=0.36/0.8 s step=1234 particles=289680 eta=2m03s");

  std::ostringstream csv;
  print_jobs(csv, {job, job}, Format::csv);
  std::istringstream lines(csv.str());
  std::string l;
  std::vector<std::string> all;
  while (std::getline(lines, l)) all.push_back(l);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(split_csv_simple(all[0]).size(), split_csv_simple(all[1]).size());
  EXPECT_EQ(all[1].substr(0, 14), "job-9,RUNNING,");
}

TEST(ClientFormat, Durations) {
  EXPECT_EQ(format_duration(4.3), "4.3 s");
  EXPECT_EQ(format_duration(123), "2m03s");
  EXPECT_EQ(format_duration(7500), "2h05m");
  EXPECT_EQ(format_duration(-1), "?");
}

TEST(ClientFormat, TextTableAlignsUtf8Headers) {
  TextTable table({"name", "φ"}, {false, true});
  table.add_row({"a", "0.35"});
  table.add_row({"longer", "1"});
  std::ostringstream out;
  table.print(out);
  EXPECT_EQ(out.str(), "name       φ\na       0.35\nlonger     1\n");
}

}  // namespace
}  // namespace fourpop::client

namespace fourpop::client {
namespace {

// The coagulation table (fourpop/api/coag_columns.hpp): fractions of the total initial mass, the
// populations' φ, the fit, the growth m1/m_t, each reading back exactly; an absent population
// has an empty φ and an invalid fit empty κ and μ_pw; only settled outcomes belong in it.
TEST(ClientFormat, CoagulationRowHoldsFractionsAndReadsBackExactly) {
  v1::Outcome o = synthetic_outcome();
  o.mutable_initial()->set_target_mass_kg(2.938);
  o.mutable_initial()->set_projectile_mass_kg(0.637);
  o.mutable_provenance()->set_code_version("0.1.0+abc1234");
  o.set_settled(true);
  const auto header = coag_csv_header();
  const auto row = coag_csv_row(o);
  ASSERT_EQ(header.size(), row.size());
  auto cell = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return row[i];
    ADD_FAILURE() << "no column " << name;
    return std::string();
  };
  const double total = 2.938 + 0.637;
  EXPECT_EQ(cell("catalogue_id"), "job-7");
  EXPECT_EQ(cell("code_version"), "0.1.0+abc1234");
  EXPECT_EQ(std::stod(cell("target_mass_kg")), 2.938);
  EXPECT_EQ(std::stod(cell("projectile_radius_m")), 0.06);
  EXPECT_EQ(std::stod(cell("velocity_mps")), 17.5);
  EXPECT_EQ(std::stod(cell("largest_mass_fraction")), 2.93 / total);
  EXPECT_EQ(std::stod(cell("second_mass_fraction")), (0.1 + 0.2) / total);
  EXPECT_EQ(std::stod(cell("power_law_mass_fraction")), 0.21 / total);
  EXPECT_EQ(std::stod(cell("sub_resolution_mass_fraction")), 0.012 / total);
  EXPECT_EQ(std::stod(cell("largest_filling_factor")), 0.41);
  EXPECT_EQ(std::stod(cell("power_law_kappa")), 1.0 / 3.0);
  EXPECT_EQ(std::stod(cell("power_law_mu")), 0.2);
  EXPECT_EQ(std::stod(cell("largest_growth")), 2.93 / 2.938);
  EXPECT_EQ(cell("broad_class"), "FRAGMENTATION");
  EXPECT_TRUE(api::in_coag_table(o));

  o.mutable_second()->Clear();
  o.mutable_power_law_fit()->set_valid(false);
  const auto sparse = coag_csv_row(o);
  auto sparse_cell = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return sparse[i];
    return std::string("missing");
  };
  EXPECT_EQ(sparse_cell("second_mass_fraction"), "0");
  EXPECT_EQ(sparse_cell("second_filling_factor"), "");
  EXPECT_EQ(sparse_cell("power_law_kappa"), "");
  EXPECT_EQ(sparse_cell("power_law_mu"), "");
  o.set_settled(false);
  EXPECT_FALSE(api::in_coag_table(o));
}

// Every column of the coagulation table is documented, by name, in docs/analysis.md's table, and
// that table names no column the code does not write.
TEST(ClientFormat, EveryCoagulationColumnIsDocumented) {
  std::ifstream file(std::string(FOURPOP_SOURCE_DIR) + "/docs/analysis.md");
  ASSERT_TRUE(file) << "docs/analysis.md not found";
  std::string line;
  bool in_section = false;
  std::vector<std::string> documented;
  while (std::getline(file, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line.find("The coagulation table") != line.npos;
    // Rows of the section's column table: "| `name` | unit | meaning |".
    if (in_section && line.rfind("| `", 0) == 0) {
      const std::size_t end = line.find('`', 3);
      documented.push_back(line.substr(3, end - 3));
    }
  }
  EXPECT_EQ(documented, coag_csv_header());
}

}  // namespace
}  // namespace fourpop::client
