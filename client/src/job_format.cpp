#include "job_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "outcome_format.hpp"

namespace fourpop::client {
namespace {

double fraction_of(const v1::Progress& p) {
  if (p.fraction() > 0) return std::clamp(p.fraction(), 0.0, 1.0);
  if (p.end_time_s() > 0) return std::clamp(p.simulated_time_s() / p.end_time_s(), 0.0, 1.0);
  return 0.0;
}

std::string percent(double fraction) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%5.1f%%", 100.0 * fraction);
  return buffer;
}

std::string progress_cell(const v1::Job& job) {
  if (job.state() == v1::SUCCEEDED) return "100%";
  if (job.state() != v1::RUNNING) return "";
  std::string cell = percent(fraction_of(job.progress()));
  cell = cell.substr(cell.find_first_not_of(' '));
  if (!job.progress().settling().empty()) cell += " " + job.progress().settling();
  return cell;
}

}  // namespace

bool is_finished(v1::JobState state) {
  return state == v1::SUCCEEDED || state == v1::FAILED || state == v1::CANCELLED;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buffer[32];
  if (seconds < 60) {
    std::snprintf(buffer, sizeof buffer, "%.1f s", seconds);
  } else if (seconds < 3600) {
    const long s = std::lround(seconds);
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  } else {
    const long m = std::lround(seconds / 60);
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", m / 60, m % 60);
  }
  return buffer;
}

void print_job_table(std::ostream& out, const v1::Job& job) {
  out << "job:       " << job.id() << '\n'
      << "state:     " << v1::JobState_Name(job.state()) << '\n'
      << "priority:  " << job.priority() << '\n';
  if (!job.sweep_id().empty()) out << "sweep:     " << job.sweep_id() << '\n';
  out << "spec:      " << describe_spec(job.spec()) << '\n'
      << "created:   " << job.created_at() << '\n';
  if (!job.started_at().empty()) out << "started:   " << job.started_at() << '\n';
  if (!job.finished_at().empty()) out << "finished:  " << job.finished_at() << '\n';
  if (job.attempts() > 0) out << "attempts:  " << job.attempts() << '\n';
  if (job.state() == v1::RUNNING) out << "progress:  " << progress_bar(job.progress()) << '\n';
  if (!job.error().empty()) out << "error:     " << job.error() << '\n';
}

void print_jobs_table(std::ostream& out, const std::vector<v1::Job>& jobs) {
  TextTable table({"job", "state", "priority", "v0 m/s", "r_t m", "φ_t", "r_p m", "φ_p", "b m",
                   "progress", "sweep", "created"},
                  {false, false, true, true, true, true, true, true, true, true, false, false});
  for (const auto& job : jobs) {
    const auto& s = job.spec();
    table.add_row({job.id(), v1::JobState_Name(job.state()), std::to_string(job.priority()),
                   readable(s.velocity_mps()), readable(s.target().radius_m()),
                   readable(s.target().filling_factor()), readable(s.projectile().radius_m()),
                   readable(s.projectile().filling_factor()), readable(s.impact_parameter_m()),
                   progress_cell(job), job.sweep_id(), job.created_at()});
  }
  table.print(out);
}

std::vector<std::string> job_csv_header() {
  return {"job_id",
          "state",
          "priority",
          "sweep_id",
          "target_radius_m",
          "target_filling_factor",
          "projectile_radius_m",
          "projectile_filling_factor",
          "velocity_mps",
          "impact_parameter_m",
          "lattice_spacing_m",
          "end_time_s",
          "simulated_time_s",
          "fraction",
          "created_at",
          "started_at",
          "finished_at",
          "attempts",
          "error"};
}

std::vector<std::string> job_csv_row(const v1::Job& job) {
  const auto& s = job.spec();
  return {job.id(),
          v1::JobState_Name(job.state()),
          std::to_string(job.priority()),
          job.sweep_id(),
          exact(s.target().radius_m()),
          exact(s.target().filling_factor()),
          exact(s.projectile().radius_m()),
          exact(s.projectile().filling_factor()),
          exact(s.velocity_mps()),
          exact(s.impact_parameter_m()),
          exact(s.lattice_spacing_m()),
          s.has_end_time_s() ? exact(s.end_time_s()) : "",  // "" = automatic cap
          exact(job.progress().simulated_time_s()),
          exact(fraction_of(job.progress())),
          job.created_at(),
          job.started_at(),
          job.finished_at(),
          std::to_string(job.attempts()),
          job.error()};
}

void print_job(std::ostream& out, const v1::Job& job, Format format) {
  switch (format) {
    case Format::table:
      print_job_table(out, job);
      break;
    case Format::json:
      out << json_text(job, true) << '\n';
      break;
    case Format::jsonl:
      out << json_text(job, false) << '\n';
      break;
    case Format::csv:
      write_csv_row(out, job_csv_header());
      write_csv_row(out, job_csv_row(job));
      break;
  }
}

void print_jobs(std::ostream& out, const std::vector<v1::Job>& jobs, Format format) {
  switch (format) {
    case Format::table:
      print_jobs_table(out, jobs);
      break;
    case Format::json: {
      // One JSON array of Job objects, so `--format json` stays one parseable document.
      out << "[";
      for (std::size_t i = 0; i < jobs.size(); ++i)
        out << (i ? ",\n" : "\n") << json_text(jobs[i], true);
      out << (jobs.empty() ? "]\n" : "\n]\n");
      break;
    }
    case Format::jsonl:
      for (const auto& job : jobs) out << json_text(job, false) << '\n';
      break;
    case Format::csv:
      write_csv_row(out, job_csv_header());
      for (const auto& job : jobs) write_csv_row(out, job_csv_row(job));
      break;
  }
}

std::string progress_bar(const v1::Progress& p, std::size_t bar_width) {
  const double fraction = fraction_of(p);
  const auto filled = static_cast<std::size_t>(fraction * double(bar_width));
  std::string bar = "[";
  for (std::size_t i = 0; i < bar_width; ++i) bar += i < filled ? '=' : (i == filled ? '>' : ' ');
  bar += "] " + percent(fraction) + "  t " + readable(p.simulated_time_s()) + "/" +
         readable(p.end_time_s()) + " s  step " + std::to_string(p.step()) + "  " +
         std::to_string(p.particles()) + " particles";
  if (!p.settling().empty()) bar += "  " + p.settling();
  // The ETA is to the cap: a run that settles first ends sooner. None before a rate is known (the
  // first report of a run, also of one resumed from a checkpoint part-way).
  if (fraction > 0 && fraction < 1 && p.eta_s() > 0) bar += "  ETA " + format_duration(p.eta_s());
  return bar;
}

std::string progress_line(const v1::Job& job) {
  const auto& p = job.progress();
  std::string line = "job " + job.id() + " " + v1::JobState_Name(job.state());
  if (job.state() == v1::RUNNING) {
    std::string pct = percent(fraction_of(p));
    line += " " + pct.substr(pct.find_first_not_of(' ')) + " t=" + readable(p.simulated_time_s()) +
            "/" + readable(p.end_time_s()) + " s step=" + std::to_string(p.step()) +
            " particles=" + std::to_string(p.particles()) + " eta=" + format_duration(p.eta_s());
    if (!p.settling().empty()) line += " settling=\"" + p.settling() + "\"";
  }
  if (!job.error().empty()) line += ": " + job.error();
  return line;
}

}  // namespace fourpop::client
