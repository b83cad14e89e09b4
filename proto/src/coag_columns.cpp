#include "fourpop/api/coag_columns.hpp"

namespace fourpop::api {
namespace {

using Get = std::function<CellValue(const v1::Outcome&)>;

double total_mass(const v1::Outcome& o) {
  return o.initial().target_mass_kg() + o.initial().projectile_mass_kg();
}

// m / (m_t + m_p), or empty for a record without initial masses.
CellValue fraction_of_total(const v1::Outcome& o, double mass) {
  const double total = total_mass(o);
  if (!(total > 0)) return std::monostate{};
  return mass / total;
}

// A population's mass-weighted φ, empty where the population is absent (no mass).
CellValue filling_factor(const v1::Population& p) {
  if (!(p.mass_kg() > 0)) return std::monostate{};
  return p.filling_factor_mean();
}

void add_population(std::vector<CoagColumn>& c, const std::string& prefix,
                    const v1::Population& (v1::Outcome::*population)() const) {
  c.push_back({prefix + "_mass_fraction", "1", [population](const v1::Outcome& o) {
                 return fraction_of_total(o, (o.*population)().mass_kg());
               }});
  c.push_back({prefix + "_filling_factor", "1",
               [population](const v1::Outcome& o) { return filling_factor((o.*population)()); }});
}

std::vector<CoagColumn> make_columns() {
  std::vector<CoagColumn> c;
  c.push_back({"catalogue_id", "", [](const v1::Outcome& o) -> CellValue { return o.job_id(); }});
  c.push_back({"code_version", "",
               [](const v1::Outcome& o) -> CellValue { return o.provenance().code_version(); }});
  // The inputs.
  c.push_back({"target_mass_kg", "kg",
               [](const v1::Outcome& o) -> CellValue { return o.initial().target_mass_kg(); }});
  c.push_back({"projectile_mass_kg", "kg",
               [](const v1::Outcome& o) -> CellValue { return o.initial().projectile_mass_kg(); }});
  c.push_back({"target_radius_m", "m",
               [](const v1::Outcome& o) -> CellValue { return o.spec().target().radius_m(); }});
  c.push_back({"projectile_radius_m", "m",
               [](const v1::Outcome& o) -> CellValue { return o.spec().projectile().radius_m(); }});
  c.push_back({"target_filling_factor", "1", [](const v1::Outcome& o) -> CellValue {
                 return o.spec().target().filling_factor();
               }});
  c.push_back({"projectile_filling_factor", "1", [](const v1::Outcome& o) -> CellValue {
                 return o.spec().projectile().filling_factor();
               }});
  c.push_back({"velocity_mps", "m/s",
               [](const v1::Outcome& o) -> CellValue { return o.spec().velocity_mps(); }});
  c.push_back({"impact_parameter_m", "m",
               [](const v1::Outcome& o) -> CellValue { return o.spec().impact_parameter_m(); }});
  c.push_back({"lattice_spacing_m", "m",
               [](const v1::Outcome& o) -> CellValue { return o.spec().lattice_spacing_m(); }});
  // The four populations, the fit and the growth: the outcome quantities.
  const std::size_t first_result = c.size();
  add_population(c, "largest", &v1::Outcome::largest);
  add_population(c, "second", &v1::Outcome::second);
  add_population(c, "power_law", &v1::Outcome::power_law);
  add_population(c, "sub_resolution", &v1::Outcome::sub_resolution);
  c.push_back({"removed_mass_fraction", "1",
               [](const v1::Outcome& o) { return fraction_of_total(o, o.removed_mass_kg()); }});
  // m_cum(m_f) = (m_f/μ_pw)^κ, masses normalised by m_pw; empty without a valid fit.
  c.push_back({"power_law_kappa", "1", [](const v1::Outcome& o) -> CellValue {
                 if (!o.power_law_fit().valid()) return std::monostate{};
                 return o.power_law_fit().kappa();
               }});
  c.push_back({"power_law_mu", "1", [](const v1::Outcome& o) -> CellValue {
                 if (!o.power_law_fit().valid()) return std::monostate{};
                 return o.power_law_fit().mu_pw();
               }});
  c.push_back({"largest_growth", "1", [](const v1::Outcome& o) -> CellValue {
                 const double target = o.initial().target_mass_kg();
                 if (!(target > 0)) return std::monostate{};
                 return o.largest().mass_kg() / target;
               }});
  for (std::size_t k = first_result; k < c.size(); ++k) c[k].result = true;
  c.push_back({"broad_class", "", [](const v1::Outcome& o) -> CellValue {
                 return v1::BroadClass_Name(o.classification().broad());
               }});
  return c;
}

}  // namespace

const std::vector<CoagColumn>& coag_columns() {
  static const std::vector<CoagColumn> columns = make_columns();
  return columns;
}

bool in_coag_table(const v1::Outcome& outcome) {
  return outcome.settled();
}

}  // namespace fourpop::api
