#pragma once
// How jobs and their progress are shown.
#include <ostream>
#include <string>
#include <vector>

#include "fourpop/v1/service.pb.h"
#include "output.hpp"

namespace fourpop::client {

bool is_finished(v1::JobState state);

// "45.2 s", "3m07s", "2h05m": a wall-time estimate for people.
std::string format_duration(double seconds);

// A key: value block for one job.
void print_job_table(std::ostream& out, const v1::Job& job);

// One row per job: id, state, priority, v0, radii, φ, progress, created.
void print_jobs_table(std::ostream& out, const std::vector<v1::Job>& jobs);
std::vector<std::string> job_csv_header();
std::vector<std::string> job_csv_row(const v1::Job& job);

// Prints one job (status, cancel, submit without --wait) in `format`.
void print_job(std::ostream& out, const v1::Job& job, Format format);
void print_jobs(std::ostream& out, const std::vector<v1::Job>& jobs, Format format);

// Live bar for a terminal: "[=====>    ]  45.2%  t 0.36/0.8 s  step 1234  289680 particles  ETA
// 2m03s".
std::string progress_bar(const v1::Progress& progress, std::size_t bar_width = 30);
// Plain line for a log: "job J RUNNING 45.2% t=0.36/0.8 s step=1234 particles=289680 eta=123s".
std::string progress_line(const v1::Job& job);

}  // namespace fourpop::client
