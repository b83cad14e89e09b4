#include "report/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "exit_codes.hpp"
#include "fourpop/analysis/power_law_fit.hpp"
#include "fourpop/api/outcome_columns.hpp"
#include "output.hpp"
#include "report/figure.hpp"

namespace fourpop::client::report {
namespace {

namespace fs = std::filesystem;

struct Population {
  const char* key;    // CSV and file prefix
  const char* label;  // legend
  const v1::Population& (v1::Outcome::*get)() const;
  std::array<double, 3> rgb;
};

const Population kPopulations[] = {
    {"largest", "largest", &v1::Outcome::largest, {0.12, 0.47, 0.71}},
    {"second", "second largest", &v1::Outcome::second, {1.0, 0.50, 0.05}},
    {"power_law", "power law", &v1::Outcome::power_law, {0.17, 0.63, 0.17}},
    {"sub_resolution", "sub-resolution", &v1::Outcome::sub_resolution, {0.84, 0.15, 0.16}},
};

Marker class_marker(v1::BroadClass broad) {
  switch (broad) {
    case v1::STICKING:
      return Marker::circle;
    case v1::BOUNCING:
      return Marker::triangle;
    case v1::FRAGMENTATION:
      return Marker::square;
    default:
      return Marker::cross;
  }
}

// One point of the sweep: its parameter value and its outcome.
struct Row {
  double x;
  const v1::Outcome* outcome;
};

std::function<double(const v1::Outcome&)> parameter_getter(const std::string& name) {
  for (const api::OutcomeColumn& c : api::outcome_columns())
    if (c.home == api::ColumnHome::specs && c.kind == api::ColumnKind::number && c.csv_name == name)
      return [get = c.get](const v1::Outcome& o) {
        const api::CellValue v = get(o);
        const double* d = std::get_if<double>(&v);
        return d ? *d : NAN;
      };
  std::string allowed;
  for (const std::string& p : report_parameters()) allowed += (allowed.empty() ? "" : ", ") + p;
  throw CommandError(ExitCode::usage, "--parameter '" + name +
                                          "' is not a spec parameter (allowed: " + allowed + ")");
}

double total_mass(const v1::Outcome& o) {
  return o.initial().target_mass_kg() + o.initial().projectile_mass_kg();
}

std::string number_cell(double v) {
  return std::isfinite(v) ? exact(v) : "";
}

// The marker legend: the classes present, and the unsettled points named by their parameter.
std::vector<MarkerKey> marker_keys(const std::vector<Row>& rows, const std::string& parameter) {
  std::vector<MarkerKey> keys;
  std::map<v1::BroadClass, bool> present;
  std::string unsettled;
  for (const Row& r : rows) {
    present[r.outcome->classification().broad()] = true;
    if (!r.outcome->settled()) unsettled += (unsettled.empty() ? "" : ", ") + readable(r.x);
  }
  const std::pair<v1::BroadClass, const char*> names[] = {{v1::BOUNCING, "bouncing"},
                                                          {v1::STICKING, "sticking"},
                                                          {v1::FRAGMENTATION, "fragmentation"},
                                                          {v1::UNRESOLVED, "unresolved"}};
  for (const auto& [broad, name] : names)
    if (present.contains(broad)) keys.push_back({class_marker(broad), false, name});
  if (!unsettled.empty())
    keys.push_back({Marker::circle, true, "open: not settled, " + parameter + " " + unsettled});
  return keys;
}

// A figure of the sweep: a title, the shared x axis, a y axis and the marker legend. (Built
// field by field: GCC 12 warns of an uninitialised string in the nested aggregate initialiser.)
Figure sweep_figure(std::string title, const Axis& x, std::string y_label,
                    std::optional<double> y_min, std::optional<double> y_max,
                    const std::vector<MarkerKey>& keys) {
  Figure f;
  f.title = std::move(title);
  f.x = x;
  f.y.label = std::move(y_label);
  f.y.min = y_min;
  f.y.max = y_max;
  f.markers = keys;
  return f;
}

// The point of a sweep's row at height y: its marker is the row's broad class, open if unsettled.
Point sweep_point(const Row& r, double y) {
  return {r.x, y, class_marker(r.outcome->classification().broad()), !r.outcome->settled()};
}

class Writer {
 public:
  Writer(std::string directory, std::vector<std::string>& written)
      : directory_(std::move(directory)), written_(written) {}

  void csv(const std::string& name, const std::vector<std::string>& header,
           const std::vector<std::vector<std::string>>& rows) {
    const std::string path = (fs::path(directory_) / name).string();
    std::ofstream out(path);
    if (!out) throw std::runtime_error("cannot write " + path);
    write_csv_row(out, header);
    for (const auto& row : rows) write_csv_row(out, row);
    out.close();
    if (!out) throw std::runtime_error("cannot write " + path);
    written_.push_back(path);
  }

  void png(const std::string& name, const Figure& figure) {
    const std::string path = (fs::path(directory_) / name).string();
    write_png(figure, path);
    written_.push_back(path);
  }

 private:
  std::string directory_;
  std::vector<std::string>& written_;
};

// The four populations' masses over the total mass (the seed paper's Fig. 6).
void populations(Writer& w, const std::vector<Row>& rows, const Axis& x,
                 const std::vector<MarkerKey>& keys, const std::string& parameter) {
  Figure f = sweep_figure("The four populations", x, "mass / total mass", 0.0, 1.0, keys);
  std::vector<std::vector<std::string>> table;
  for (const Population& p : kPopulations) {
    Series s{p.label, p.rgb, true, true, {}};
    for (const Row& r : rows)
      s.points.push_back(
          sweep_point(r, ((*r.outcome).*p.get)().mass_kg() / total_mass(*r.outcome)));
    f.series.push_back(std::move(s));
  }
  for (const Row& r : rows) {
    std::vector<std::string> row{r.outcome->job_id(), exact(r.x),
                                 r.outcome->settled() ? "true" : "false",
                                 v1::BroadClass_Name(r.outcome->classification().broad())};
    for (const Population& p : kPopulations)
      row.push_back(exact(((*r.outcome).*p.get)().mass_kg() / total_mass(*r.outcome)));
    table.push_back(std::move(row));
  }
  w.csv("populations.csv",
        {"job_id", parameter, "settled", "broad_class", "largest_mass_fraction",
         "second_mass_fraction", "power_law_mass_fraction", "sub_resolution_mass_fraction"},
        table);
  w.png("populations.png", f);
}

// φ1, φ2 and the power law's mass-weighted φ (the seed paper's Fig. 9); absent populations have
// none.
void filling_factors(Writer& w, const std::vector<Row>& rows, const Axis& x,
                     const std::vector<MarkerKey>& keys, const std::string& parameter) {
  Figure f = sweep_figure("Filling factors", x, "filling factor", {}, {}, keys);
  auto phi = [](const v1::Population& p) {
    return p.mass_kg() > 0 ? p.filling_factor_mean() : NAN;
  };
  std::vector<std::vector<std::string>> table;
  for (std::size_t k = 0; k < 3; ++k) {
    const Population& p = kPopulations[k];
    Series s{std::string("φ ") + p.label, p.rgb, true, true, {}};
    for (const Row& r : rows) s.points.push_back(sweep_point(r, phi(((*r.outcome).*p.get)())));
    f.series.push_back(std::move(s));
  }
  for (const Row& r : rows)
    table.push_back({r.outcome->job_id(), exact(r.x), r.outcome->settled() ? "true" : "false",
                     v1::BroadClass_Name(r.outcome->classification().broad()),
                     number_cell(phi(r.outcome->largest())), number_cell(phi(r.outcome->second())),
                     number_cell(phi(r.outcome->power_law()))});
  w.csv("filling_factors.csv",
        {"job_id", parameter, "settled", "broad_class", "largest_filling_factor",
         "second_filling_factor", "power_law_filling_factor"},
        table);
  w.png("filling_factors.png", f);
}

// The dissipated fraction, and each population's translational, rotational and vibrational
// energy over the initial energy (the seed paper's Figs. 10 and 11).
void energies(Writer& w, const std::vector<Row>& rows, const Axis& x,
              const std::vector<MarkerKey>& keys, const std::string& parameter) {
  struct Kind {
    const char* key;
    double (v1::Population::*get)() const;
  };
  const Kind kinds[] = {{"translational", &v1::Population::translational_energy_j},
                        {"rotational", &v1::Population::rotational_energy_j},
                        {"vibrational", &v1::Population::vibrational_energy_j}};
  auto fraction = [](const v1::Outcome& o, double e) {
    return o.energy().initial_j() > 0 ? e / o.energy().initial_j() : NAN;
  };
  Figure dissipated =
      sweep_figure("Dissipated energy", x, "dissipated / initial energy", 0.0, 1.0, keys);
  Series d{"dissipated", {0, 0, 0}, true, true, {}};
  for (const Row& r : rows)
    d.points.push_back(sweep_point(r, fraction(*r.outcome, r.outcome->energy().dissipated_j())));
  dissipated.series.push_back(std::move(d));
  w.png("energy_dissipated.png", dissipated);

  std::vector<std::string> header{"job_id", parameter, "settled", "broad_class",
                                  "dissipated_fraction"};
  for (const Kind& k : kinds)
    for (const Population& p : kPopulations)
      header.push_back(std::string(p.key) + "_" + k.key + "_fraction");
  std::vector<std::vector<std::string>> table;
  for (const Row& r : rows) {
    std::vector<std::string> row{
        r.outcome->job_id(), exact(r.x), r.outcome->settled() ? "true" : "false",
        v1::BroadClass_Name(r.outcome->classification().broad()),
        number_cell(fraction(*r.outcome, r.outcome->energy().dissipated_j()))};
    for (const Kind& k : kinds)
      for (const Population& p : kPopulations)
        row.push_back(number_cell(fraction(*r.outcome, (((*r.outcome).*p.get)().*k.get)())));
    table.push_back(std::move(row));
  }
  w.csv("energies.csv", header, table);

  for (const Kind& k : kinds) {
    // Energies span decades: a log axis wherever the positive values do.
    double lo = INFINITY, hi = 0;
    Figure f = sweep_figure(std::string("Energy: ") + k.key, x,
                            std::string(k.key) + " / initial energy", {}, {}, keys);
    for (const Population& p : kPopulations) {
      Series s{p.label, p.rgb, true, true, {}};
      for (const Row& r : rows) {
        const double v = fraction(*r.outcome, (((*r.outcome).*p.get)().*k.get)());
        if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
        s.points.push_back(sweep_point(r, v));
      }
      f.series.push_back(std::move(s));
    }
    if (hi == 0) continue;  // nothing of this kind anywhere (e.g. rotation in head-on runs)
    // A body at rest in the centre-of-mass frame carries round-off (1e-30 of the initial
    // energy): below 1e-6 of the largest value nothing is drawn.
    f.y.log = spans_a_decade(lo, hi);
    if (f.y.log) {
      f.y.min = std::max(lo, 1e-6 * hi);
      f.y.label += " (log)";
    }
    w.png(std::string("energy_") + k.key + ".png", f);
  }
}

// A power-law population's cumulative mass distribution m_cum(m_f) and its fit (m_f/μ_pw)^κ,
// masses over m_pw (docs/model.md §6; the seed paper's Fig. 8).
void power_law(Writer& w, const Row& r, const std::string& parameter, const std::string& stem) {
  const v1::Outcome& o = *r.outcome;
  const auto& fit = o.power_law_fit();
  const std::vector<double> masses(fit.fragment_masses_kg().begin(),
                                   fit.fragment_masses_kg().end());
  const double m_pw = o.power_law().mass_kg();
  if (masses.size() < 2 || !(m_pw > 0)) return;
  const std::vector<CumulativeMassPoint> points = cumulative_mass_distribution(masses);
  Figure f;
  f.title = "Power law, " + parameter + " " + readable(r.x) +
            (o.job_id().empty() ? std::string() : " (job " + o.job_id() + ")");
  f.x.label = "fragment mass / m_pw";
  f.x.log = true;
  f.y.label = "cumulative mass fraction m_cum";
  f.y.log = true;
  Series data{"fragments", {0.17, 0.63, 0.17}, false, true, {}};
  std::vector<std::vector<std::string>> table;
  for (const auto& p : points) {
    const double m = p.fragment_mass_kg / m_pw;
    const double fitted = fit.valid() ? std::pow(m / fit.mu_pw(), fit.kappa()) : NAN;
    data.points.push_back({m, p.cumulative_fraction, Marker::circle, !o.settled()});
    table.push_back(
        {exact(p.fragment_mass_kg), exact(m), exact(p.cumulative_fraction), number_cell(fitted)});
  }
  f.series.push_back(std::move(data));
  if (fit.valid()) {
    // Over the range it was fitted on (the upper decade of fragment masses, docs/model.md §6).
    Series line{"fit (m/μ_pw)^κ over its range: κ " + readable(fit.kappa()) + ", μ_pw " +
                    readable(fit.mu_pw()),
                {0, 0, 0},
                true,
                false,
                {}};
    const double lo = fit.fit_min_mass_kg() > 0 ? fit.fit_min_mass_kg() / m_pw
                                                : points.front().fragment_mass_kg / m_pw;
    const double hi = fit.mu_pw();
    for (int k = 0; k <= 20; ++k) {
      const double m = lo * std::pow(hi / lo, k / 20.0);
      line.points.push_back({m, std::pow(m / fit.mu_pw(), fit.kappa()), Marker::circle, true});
    }
    f.series.push_back(std::move(line));
  }
  w.csv(stem + ".csv",
        {"fragment_mass_kg", "fragment_mass_over_m_pw", "cumulative_fraction", "fit"}, table);
  try {
    w.png(stem + ".png", f);
  } catch (const std::runtime_error&) {
    // Every cumulative fraction is 0 or the masses are equal: no point on a log-log axis. The
    // CSV holds them.
  }
}

}  // namespace

std::vector<std::string> report_parameters() {
  std::vector<std::string> names;
  for (const api::OutcomeColumn& c : api::outcome_columns())
    if (c.home == api::ColumnHome::specs && c.kind == api::ColumnKind::number)
      names.push_back(c.csv_name);
  return names;
}

std::vector<std::string> write_report(const std::vector<v1::Outcome>& outcomes,
                                      const std::string& parameter, const std::string& directory) {
  const auto get = parameter_getter(parameter);
  if (outcomes.empty()) throw CommandError(ExitCode::usage, "no outcome to report on");
  std::vector<Row> rows;
  for (const v1::Outcome& o : outcomes) rows.push_back({get(o), &o});
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.x < b.x; });
  fs::create_directories(directory);

  double lo = INFINITY, hi = -INFINITY;
  for (const Row& r : rows) lo = std::min(lo, r.x), hi = std::max(hi, r.x);
  Axis x{parameter, spans_a_decade(lo, hi), {}, {}};
  if (x.log) x.label += " (log)";
  const std::vector<MarkerKey> keys = marker_keys(rows, parameter);

  std::vector<std::string> written;
  Writer w(directory, written);
  populations(w, rows, x, keys, parameter);
  filling_factors(w, rows, x, keys, parameter);
  energies(w, rows, x, keys, parameter);
  // One pair of files a point, named by its job id, or (for records of local runs, which have
  // none) by its parameter value; a repeated name gets the point's index.
  std::set<std::string> stems;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const v1::Outcome& o = *rows[k].outcome;
    std::string stem =
        "power_law_" + (o.job_id().empty() ? parameter + "_" + readable(rows[k].x) : o.job_id());
    if (!stems.insert(stem).second) stem += "_" + std::to_string(k);
    power_law(w, rows[k], parameter, stem);
  }
  return written;
}

}  // namespace fourpop::client::report
