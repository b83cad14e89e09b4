#include "outcome_format.hpp"

#include <map>
#include <sstream>
#include <variant>

#include "fourpop/api/coag_columns.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/api/outcome_columns.hpp"

namespace fourpop::client {
namespace {

std::string count(std::uint64_t n) {
  return std::to_string(n);
}

struct NamedPopulation {
  const char* name;
  const v1::Population& population;
};

std::vector<NamedPopulation> populations(const v1::Outcome& o) {
  return {{"largest", o.largest()},
          {"second", o.second()},
          {"power_law", o.power_law()},
          {"sub_resolution", o.sub_resolution()}};
}

std::vector<std::string> population_cells(const v1::Population& p, std::string (*number)(double)) {
  return {number(p.mass_kg()),
          count(p.particles()),
          count(p.fragments()),
          number(p.filling_factor_mean()),
          number(p.filling_factor_min()),
          number(p.filling_factor_max()),
          number(p.translational_energy_j()),
          number(p.rotational_energy_j()),
          number(p.vibrational_energy_j()),
          number(p.speed_mps()),
          number(p.radius_m()),
          number(p.projectile_fraction())};
}

}  // namespace

std::string describe_spec(const v1::CollisionSpec& s) {
  std::ostringstream line;
  line << "target r = " << readable(s.target().radius_m())
       << " m, φ = " << readable(s.target().filling_factor())
       << "; projectile r = " << readable(s.projectile().radius_m())
       << " m, φ = " << readable(s.projectile().filling_factor())
       << "; v0 = " << readable(s.velocity_mps())
       << " m/s, b = " << readable(s.impact_parameter_m())
       << " m, Δx = " << readable(s.lattice_spacing_m()) << " m, end time "
       << (s.has_end_time_s() ? readable(s.end_time_s()) + " s" : std::string("auto"));
  return line.str();
}

void print_outcome_table(std::ostream& out, const v1::Outcome& o) {
  out << "outcome" << (o.job_id().empty() ? std::string() : " of job " + o.job_id()) << '\n';
  out << "  " << describe_spec(o.spec()) << "\n\n";

  TextTable table({"population", "mass kg", "particles", "fragments", "φ mean", "φ min", "φ max",
                   "E_trans J", "E_rot J", "E_vib J", "speed m/s", "radius m", "proj. frac"},
                  {false, true, true, true, true, true, true, true, true, true, true, true, true});
  for (const auto& [name, population] : populations(o)) {
    std::vector<std::string> row{name};
    for (auto& cell : population_cells(population, readable)) row.push_back(std::move(cell));
    table.add_row(std::move(row));
  }
  table.print(out);

  const auto& c = o.classification();
  out << "\nclassification\n"
      << "  broad:   " << v1::BroadClass_Name(c.broad()) << '\n'
      << "  Güttler: " << v1::GuttlerType_Name(c.guttler())
      << (c.transition() ? " (within tolerance of a class boundary)" : "") << '\n'
      << "  tolerances: relative mass " << readable(c.mass_tolerance()) << ", ejected particles < "
      << c.max_ejected_particles() << ", debris mass fraction "
      << readable(c.debris_mass_tolerance()) << ",\n              erosion mass fraction "
      << readable(c.erosion_mass_fraction()) << ", accretion fraction "
      << readable(c.accretion_fraction()) << '\n';
  if (!c.reason().empty()) out << "  reason:  " << c.reason() << '\n';

  out << "\nsettling\n  settled: ";
  if (o.settled())
    out << "yes, at " << readable(o.settled_time_s()) << " s";
  else
    out << "no (" << v1::NotSettledReason_Name(o.not_settled_reason()) << ")";
  out << "; stopped: " << v1::StopReason_Name(o.stop_reason()) << ", cap "
      << readable(o.end_time_cap_s()) << " s\n";

  const auto& fit = o.power_law_fit();
  out << "\npower-law fit  m_cum(m_f) = (m_f/μ_pw)^κ\n";
  if (fit.valid()) {
    out << "  κ = " << readable(fit.kappa()) << ", μ_pw = " << readable(fit.mu_pw())
        << ", R² = " << readable(fit.r_squared()) << ", " << fit.fit_points() << " fragments in ["
        << readable(fit.fit_min_mass_kg()) << ", " << readable(fit.fit_max_mass_kg()) << "] kg\n";
  } else {
    out << "  no fit (" << fit.fragment_masses_kg_size()
        << " power-law fragments, too few to fit)\n";
  }

  const auto& e = o.energy();
  out << "\nenergy budget\n";
  TextTable energy({"frame", "initial J", "final J", "dissipated J"}, {false, true, true, true});
  energy.add_row({"centre of mass", readable(e.initial_j()), readable(e.final_j()),
                  readable(e.dissipated_j())});
  energy.add_row({"lab", readable(e.lab_initial_j()), readable(e.lab_final_j()),
                  readable(e.lab_dissipated_j())});
  energy.print(out, "  ");
  out << "  removed particles: " << readable(o.removed_mass_kg()) << " kg carrying "
      << readable(e.removed_j()) << " J\n";

  const auto& t = o.mass_transfer();
  out << "\nmass transfer\n"
      << "  projectile mass in largest: " << readable(t.projectile_mass_in_largest_kg()) << " kg\n"
      << "  target mass in second:      " << readable(t.target_mass_in_second_kg()) << " kg\n";

  const auto& i = o.initial();
  out << "\ninitial bodies\n"
      << "  target:     " << readable(i.target_mass_kg()) << " kg, " << i.target_particles()
      << " particles\n"
      << "  projectile: " << readable(i.projectile_mass_kg()) << " kg, " << i.projectile_particles()
      << " particles\n";

  const auto& d = o.diagnostics();
  out << "\ndiagnostics\n"
      << "  steps " << d.steps() << " (" << d.rejected_steps() << " rejected), simulated "
      << readable(d.simulated_time_s()) << " s in " << readable(d.wall_time_s()) << " s wall, "
      << d.threads() << " threads\n"
      << "  particles " << d.particles() << " (" << d.removed_particles() << " removed), "
      << readable(d.particle_steps_per_s()) << " particle-steps/s, smallest step "
      << readable(d.min_time_step_s()) << " s\n"
      << "  conservation: linear momentum " << readable(d.linear_momentum_error())
      << ", angular momentum " << readable(d.angular_momentum_error()) << " (relative)\n"
      << "  mean step " << readable(d.mean_time_step_s()) << " s (Courant limit "
      << readable(d.mean_courant_time_step_s()) << " s); steps set by";
  // std::map order: the limiters alphabetically, so the line is the same for the same run.
  const std::map<std::string, std::uint64_t> limiters(d.steps_by_limiter().begin(),
                                                      d.steps_by_limiter().end());
  for (const auto& [limiter, steps] : limiters) out << " " << limiter << " " << steps;
  out << "\n"
      << "  energy (J): viscous " << readable(d.viscous_dissipation_j()) << ", shear plastic "
      << readable(d.von_mises_dissipation_j() + d.stress_work_residual_j()) << ", compaction "
      << readable(d.compaction_dissipation_j()) << ", expansion "
      << readable(d.expansion_dissipation_j()) << ", artificial-stress work "
      << readable(d.artificial_stress_work_j()) << ", stored "
      << readable(d.stored_elastic_energy_j()) << ", budget error "
      << readable(d.energy_budget_error_j()) << "\n"
      << "  restitution at the end " << readable(d.restitution()) << ", peak "
      << readable(d.peak_restitution()) << "; peak stored elastic "
      << readable(d.peak_stored_elastic_energy_j()) << " J; neck over the run: min p/|T| "
      << readable(d.neck_min_pressure_over_tensile_strength()) << ", max tension/|T| "
      << readable(d.neck_max_tension_over_tensile_strength()) << "\n";

  const auto& p = o.provenance();
  if (!p.code_version().empty() || !p.created_at().empty()) {
    out << "\nprovenance\n  code " << p.code_version() << ", material " << p.material().preset()
        << ", created " << p.created_at() << '\n';
  }
}

namespace {

// A cell as CSV text: numbers as the shortest exact decimal, flags true/false, empty as empty.
std::string cell_text(const api::CellValue& value) {
  if (const auto* number = std::get_if<double>(&value)) return exact(*number);
  if (const auto* n = std::get_if<std::int64_t>(&value)) return std::to_string(*n);
  if (const auto* flag = std::get_if<bool>(&value)) return *flag ? "true" : "false";
  if (const auto* text = std::get_if<std::string>(&value)) return *text;
  return "";  // empty: e.g. end_time_s when the cap is automatic
}

}  // namespace

std::vector<std::string> outcome_csv_header() {
  std::vector<std::string> header;
  for (const api::OutcomeColumn& column : api::outcome_columns())
    if (!column.csv_name.empty()) header.push_back(column.csv_name);
  return header;
}

std::vector<std::string> outcome_csv_row(const v1::Outcome& o) {
  std::vector<std::string> row;
  for (const api::OutcomeColumn& column : api::outcome_columns()) {
    if (!column.csv_name.empty()) row.push_back(cell_text(column.get(o)));
  }
  return row;
}

std::vector<std::string> coag_csv_header() {
  std::vector<std::string> header;
  for (const api::CoagColumn& column : api::coag_columns()) header.push_back(column.name);
  return header;
}

std::vector<std::string> coag_csv_row(const v1::Outcome& o) {
  std::vector<std::string> row;
  for (const api::CoagColumn& column : api::coag_columns()) row.push_back(cell_text(column.get(o)));
  return row;
}

std::string json_text(const google::protobuf::Message& message, bool pretty) {
  std::string text = api::to_json(message, pretty);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

void print_outcome(std::ostream& out, const v1::Outcome& outcome, Format format) {
  switch (format) {
    case Format::table:
      print_outcome_table(out, outcome);
      break;
    case Format::json:
      out << json_text(outcome, true) << '\n';
      break;
    case Format::jsonl:
      out << json_text(outcome, false) << '\n';
      break;
    case Format::csv:
      write_csv_row(out, outcome_csv_header());
      write_csv_row(out, outcome_csv_row(outcome));
      break;
  }
}

}  // namespace fourpop::client
