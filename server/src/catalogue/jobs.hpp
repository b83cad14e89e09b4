#pragma once
// The rows of `jobs j JOIN specs s` read into a Job: shared by the queue transitions (jobs.cpp)
// and the listings and queries (queries.cpp).
#include <cstdint>
#include <iterator>
#include <string>

#include "catalogue/sqlite.hpp"
#include "fourpop/api/convert.hpp"
#include "job/job.hpp"

namespace fourpop::catalogue {

// One column of `jobs j JOIN specs s` and the part of a Job it fills.
struct JobColumn {
  const char* name;
  void (*read)(const Statement& row, int column, server::Job& job);
};

// The columns read into a Job, in SELECT order. specs.end_time_s is the end time the job service
// resolved at submission (the automatic cap where the spec leaves it unset).
inline constexpr JobColumn kJobColumns[] = {
    {"j.id", [](const Statement& r, int c, server::Job& j) { j.id = r.column_text(c); }},
    {"j.state",
     [](const Statement& r, int c, server::Job& j) {
       j.state = server::job_state_from_name(r.column_text(c)).value_or(server::JobState::queued);
     }},
    {"j.priority",
     [](const Statement& r, int c, server::Job& j) { j.priority = int(r.column_int(c)); }},
    {"j.sweep_id",
     [](const Statement& r, int c, server::Job& j) { j.sweep_id = r.column_text(c); }},
    {"j.created_at",
     [](const Statement& r, int c, server::Job& j) { j.created_at = r.column_text(c); }},
    {"j.started_at",
     [](const Statement& r, int c, server::Job& j) { j.started_at = r.column_text(c); }},
    {"j.finished_at",
     [](const Statement& r, int c, server::Job& j) { j.finished_at = r.column_text(c); }},
    {"j.error", [](const Statement& r, int c, server::Job& j) { j.error = r.column_text(c); }},
    {"j.attempts", [](const Statement& r, int c,
                      server::Job& j) { j.attempts = std::uint32_t(r.column_int(c)); }},
    {"j.progress_simulated_time_s",
     [](const Statement& r, int c, server::Job& j) {
       j.progress.simulated_time_s = r.column_double(c);
     }},
    {"j.progress_end_time_s",
     [](const Statement& r, int c, server::Job& j) { j.progress.end_time_s = r.column_double(c); }},
    {"j.progress_step", [](const Statement& r, int c,
                           server::Job& j) { j.progress.step = std::uint64_t(r.column_int(c)); }},
    {"j.progress_particles",
     [](const Statement& r, int c, server::Job& j) {
       j.progress.particles = std::uint64_t(r.column_int(c));
     }},
    {"j.progress_eta_s",
     [](const Statement& r, int c, server::Job& j) { j.progress.eta_s = r.column_double(c); }},
    {"j.progress_settling",
     [](const Statement& r, int c, server::Job& j) { j.progress.settling = r.column_text(c); }},
    {"j.code_version",
     [](const Statement& r, int c, server::Job& j) { j.code_version = r.column_text(c); }},
    {"s.spec_json",
     [](const Statement& r, int c, server::Job& j) {
       j.spec = api::from_proto(api::spec_from_json(r.column_text(c)));
     }},
    {"s.end_time_s",
     [](const Statement& r, int c, server::Job& j) { j.end_time_s = r.column_double(c); }},
};
inline constexpr int kJobColumnCount = int(std::size(kJobColumns));

// "j.id, j.state, ...": the SELECT list of kJobColumns.
const std::string& job_column_list();

// The Job in kJobColumns starting at column `first` of the current row.
server::Job read_job(const Statement& row, int first = 0);

}  // namespace fourpop::catalogue
