// The catalogue's jobs: submission (with duplicate detection and sweeps) and the queue's
// transitions, each with its event, plus the reads of one job.
#include "catalogue/jobs.hpp"

#include <algorithm>
#include <set>

#include "catalogue/catalogue.hpp"
#include "fourpop/api/convert.hpp"

namespace fourpop::catalogue {

namespace {

// The specs table's search columns beside canonical_spec, spec_json and material_preset: what
// queries filter and sort on, so each is a column of its own.
struct SpecColumn {
  const char* name;
  double (*value)(const NewJob& job);
};
constexpr SpecColumn kSpecColumns[] = {
    {"target_radius_m", [](const NewJob& j) { return j.spec.target.radius_m; }},
    {"target_filling_factor", [](const NewJob& j) { return j.spec.target.filling_factor; }},
    {"projectile_radius_m", [](const NewJob& j) { return j.spec.projectile.radius_m; }},
    {"projectile_filling_factor", [](const NewJob& j) { return j.spec.projectile.filling_factor; }},
    {"velocity_mps", [](const NewJob& j) { return j.spec.velocity_mps; }},
    {"impact_parameter_m", [](const NewJob& j) { return j.spec.impact_parameter_m; }},
    {"lattice_spacing_m", [](const NewJob& j) { return j.spec.lattice_spacing_m; }},
    {"end_time_s", [](const NewJob& j) { return j.end_time_s; }},
};
constexpr int kSpecColumnCount = int(std::size(kSpecColumns));

std::string spec_insert_sql() {
  std::string names = "canonical_spec, spec_json, material_preset", values = "?, ?, ?";
  for (const SpecColumn& column : kSpecColumns) {
    names += ", " + std::string(column.name);
    values += ", ?";
  }
  return "INSERT INTO specs (" + names + ") VALUES (" + values +
         ") ON CONFLICT (canonical_spec) DO NOTHING";
}

}  // namespace

const std::string& job_column_list() {
  static const std::string list = [] {
    std::string out;
    for (const JobColumn& column : kJobColumns)
      out += (out.empty() ? "" : ", ") + std::string(column.name);
    return out;
  }();
  return list;
}

Job read_job(const Statement& row, int first) {
  Job job;
  for (int k = 0; k < kJobColumnCount; ++k) kJobColumns[k].read(row, first + k, job);
  return job;
}

void Catalogue::insert_event(const std::string& job_id, std::optional<JobState> from, JobState to,
                             const std::string& reason, const std::string& at) {
  auto statement = writer_->prepare(
      "INSERT INTO events (job_id, at, from_state, to_state, reason) VALUES (?, ?, ?, ?, ?)");
  statement.bind(1, job_id).bind(2, at);
  if (from)
    statement.bind(3, server::job_state_name(*from));
  else
    statement.bind(3, std::nullopt);
  statement.bind(4, server::job_state_name(to)).bind(5, reason);
  statement.run();
}

std::vector<Submitted> Catalogue::submit(const std::vector<NewJob>& jobs,
                                         const std::string& code_version, std::uint64_t max_queued,
                                         const std::optional<SweepRecord>& sweep) {
  std::vector<Submitted> results;
  std::vector<std::string> ids;
  {
    std::lock_guard lock(writer_mutex_);
    WriteTransaction transaction(*writer_);
    const std::string now = server::utc_now();
    auto find_existing = writer_->prepare(
        "SELECT j.id FROM jobs j JOIN specs s ON s.id = j.spec_id "
        "WHERE s.canonical_spec = ? AND j.code_version = ? "
        "AND j.state IN ('QUEUED', 'RUNNING', 'SUCCEEDED') ORDER BY j.seq DESC LIMIT 1");
    auto insert_spec = writer_->prepare(spec_insert_sql());
    auto find_spec = writer_->prepare("SELECT id FROM specs WHERE canonical_spec = ?");
    auto insert_job = writer_->prepare(
        "INSERT INTO jobs (id, spec_id, code_version, state, priority, sweep_id, created_at) "
        "VALUES (?, ?, ?, 'QUEUED', ?, ?, ?)");
    std::uint64_t added = 0;
    std::set<std::string> seen_in_request;
    std::vector<bool> duplicate;
    for (const auto& job : jobs) {
      find_existing.reset();
      find_existing.bind(1, job.canonical_spec).bind(2, code_version);
      if (find_existing.step()) {
        ids.push_back(find_existing.column_text(0));
        duplicate.push_back(true);
        continue;
      }
      insert_spec.reset();
      insert_spec.bind(1, job.canonical_spec)
          .bind(2, job.spec_json)
          .bind(3, job.spec.material.preset);
      for (int k = 0; k < kSpecColumnCount; ++k)
        insert_spec.bind(4 + k, kSpecColumns[k].value(job));
      insert_spec.run();
      find_spec.reset();
      find_spec.bind(1, job.canonical_spec);
      find_spec.step();
      const std::int64_t spec_id = find_spec.column_int(0);
      insert_job.reset();
      insert_job.bind(1, job.id).bind(2, spec_id).bind(3, code_version).bind(4, job.priority);
      if (sweep)
        insert_job.bind(5, sweep->id);
      else
        insert_job.bind(5, std::nullopt);
      insert_job.bind(6, now);
      insert_job.run();
      insert_event(job.id, std::nullopt, JobState::queued,
                   sweep ? "submitted in sweep " + sweep->id : "submitted", now);
      ids.push_back(job.id);
      duplicate.push_back(false);
      ++added;
    }
    if (added > 0) {
      auto count = writer_->prepare("SELECT count(*) FROM jobs WHERE state = 'QUEUED'");
      count.step();
      const auto queued = static_cast<std::uint64_t>(count.column_int(0));
      if (queued > max_queued)
        throw server::ResourceExhausted("the queue holds " + std::to_string(queued - added) +
                                        " jobs; adding " + std::to_string(added) +
                                        " would exceed --max-queued " + std::to_string(max_queued));
    }
    if (sweep) {
      auto insert_sweep = writer_->prepare(
          "INSERT INTO sweeps (id, created_at, base_spec_json, grid_json, points) VALUES (?, ?, ?, "
          "?, ?)");
      insert_sweep.bind(1, sweep->id)
          .bind(2, now)
          .bind(3, sweep->base_spec_json)
          .bind(4, sweep->grid_json)
          .bind(5, static_cast<std::int64_t>(jobs.size()));
      insert_sweep.run();
      auto member = writer_->prepare(
          "INSERT INTO sweep_jobs (sweep_id, job_id, position) VALUES (?, ?, ?) "
          "ON CONFLICT DO NOTHING");
      for (std::size_t i = 0; i < ids.size(); ++i) {
        member.reset();
        member.bind(1, sweep->id).bind(2, ids[i]).bind(3, static_cast<std::int64_t>(i));
        member.run();
      }
    }
    transaction.commit();
    for (std::size_t i = 0; i < ids.size(); ++i) results.push_back({Job{}, duplicate[i]});
  }
  for (std::size_t i = 0; i < ids.size(); ++i) results[i].job = get_job(ids[i]);
  return results;
}

std::optional<Job> Catalogue::claim_next() {
  std::string id;
  {
    std::lock_guard lock(writer_mutex_);
    WriteTransaction transaction(*writer_);
    const std::string now = server::utc_now();
    auto claim = writer_->prepare(
        "UPDATE jobs SET state = 'RUNNING', started_at = ?, attempts = attempts + 1 "
        "WHERE seq = (SELECT seq FROM jobs WHERE state = 'QUEUED' ORDER BY priority DESC, seq "
        "LIMIT 1) "
        "RETURNING id, attempts");
    claim.bind(1, now);
    if (!claim.step()) return std::nullopt;
    id = claim.column_text(0);
    const auto attempt = claim.column_int(1);
    claim.run();
    insert_event(id, JobState::queued, JobState::running,
                 "started (attempt " + std::to_string(attempt) + ")", now);
    transaction.commit();
  }
  return get_job(id);
}

void Catalogue::record_progress(const std::string& job_id, const JobProgress& progress) {
  std::lock_guard lock(writer_mutex_);
  WriteTransaction transaction(*writer_);
  auto update = writer_->prepare(
      "UPDATE jobs SET progress_simulated_time_s = ?, progress_end_time_s = ?, progress_step = ?, "
      "progress_particles = ?, progress_eta_s = ?, progress_settling = ? WHERE id = ? AND state = "
      "'RUNNING'");
  update.bind(1, std::max(0.0, progress.simulated_time_s))
      .bind(2, std::max(0.0, progress.end_time_s))
      .bind(3, progress.step)
      .bind(4, progress.particles)
      .bind(5, progress.eta_s)
      .bind(6, progress.settling)
      .bind(7, job_id);
  update.run();
  transaction.commit();
}

void Catalogue::record_failure(const std::string& job_id, const std::string& error) {
  std::lock_guard lock(writer_mutex_);
  WriteTransaction transaction(*writer_);
  const std::string now = server::utc_now();
  auto update = writer_->prepare(
      "UPDATE jobs SET state = 'FAILED', finished_at = ?, error = ? WHERE id = ? AND state = "
      "'RUNNING'");
  update.bind(1, now).bind(2, error.empty() ? std::string("unknown error") : error).bind(3, job_id);
  update.run();
  if (writer_->changes() != 1) return;
  insert_event(job_id, JobState::running, JobState::failed, error, now);
  transaction.commit();
}

bool Catalogue::record_cancelled(const std::string& job_id, const std::string& reason) {
  std::lock_guard lock(writer_mutex_);
  WriteTransaction transaction(*writer_);
  const std::string now = server::utc_now();
  auto select = writer_->prepare("SELECT state FROM jobs WHERE id = ?");
  select.bind(1, job_id);
  if (!select.step()) return false;
  const auto before = server::job_state_from_name(select.column_text(0));
  if (before != JobState::queued && before != JobState::running) return false;
  auto update =
      writer_->prepare("UPDATE jobs SET state = 'CANCELLED', finished_at = ? WHERE id = ?");
  update.bind(1, now).bind(2, job_id);
  update.run();
  insert_event(job_id, before, JobState::cancelled, reason, now);
  transaction.commit();
  return true;
}

void Catalogue::requeue(const std::string& job_id, const std::string& reason) {
  std::lock_guard lock(writer_mutex_);
  WriteTransaction transaction(*writer_);
  const std::string now = server::utc_now();
  auto update = writer_->prepare(
      "UPDATE jobs SET state = 'QUEUED', started_at = NULL, progress_simulated_time_s = 0, "
      "progress_step = 0, progress_eta_s = NULL WHERE id = ? AND state = 'RUNNING'");
  update.bind(1, job_id);
  update.run();
  if (writer_->changes() != 1) return;
  insert_event(job_id, JobState::running, JobState::queued, reason, now);
  transaction.commit();
}

void Catalogue::record_note(const std::string& job_id, const std::string& reason) {
  std::lock_guard lock(writer_mutex_);
  WriteTransaction transaction(*writer_);
  {
    auto running = writer_->prepare("SELECT 1 FROM jobs WHERE id = ? AND state = 'RUNNING'");
    running.bind(1, job_id);
    if (!running.step()) return;
  }
  insert_event(job_id, JobState::running, JobState::running, reason, server::utc_now());
  transaction.commit();
}

int Catalogue::requeue_running(const std::string& reason) {
  std::lock_guard lock(writer_mutex_);
  WriteTransaction transaction(*writer_);
  const std::string now = server::utc_now();
  auto update = writer_->prepare(
      "UPDATE jobs SET state = 'QUEUED', started_at = NULL, progress_simulated_time_s = 0, "
      "progress_step = 0, progress_eta_s = NULL WHERE state = 'RUNNING' RETURNING id");
  std::vector<std::string> ids;
  while (update.step()) ids.push_back(update.column_text(0));
  for (const auto& id : ids) insert_event(id, JobState::running, JobState::queued, reason, now);
  transaction.commit();
  return static_cast<int>(ids.size());
}

std::optional<Job> Catalogue::find_job(const std::string& job_id) {
  ReaderLease reader(*this);
  auto select = reader->prepare("SELECT " + job_column_list() +
                                " FROM jobs j JOIN specs s ON s.id = j.spec_id WHERE j.id = ?");
  select.bind(1, job_id);
  if (!select.step()) return std::nullopt;
  return read_job(select);
}

Job Catalogue::get_job(const std::string& job_id) {
  auto job = find_job(job_id);
  if (!job) throw server::NotFound("no job " + job_id);
  return *job;
}

std::vector<JobEvent> Catalogue::events(const std::string& job_id) {
  ReaderLease reader(*this);
  auto select = reader->prepare(
      "SELECT at, from_state, to_state, reason FROM events WHERE job_id = ? ORDER BY id");
  select.bind(1, job_id);
  std::vector<JobEvent> events;
  while (select.step()) {
    JobEvent event;
    event.at = select.column_text(0);
    if (!select.is_null(1)) event.from = server::job_state_from_name(select.column_text(1));
    event.to = server::job_state_from_name(select.column_text(2)).value_or(JobState::queued);
    event.reason = select.column_text(3);
    events.push_back(std::move(event));
  }
  return events;
}

std::uint64_t Catalogue::count_jobs(JobState state) {
  ReaderLease reader(*this);
  auto select = reader->prepare("SELECT count(*) FROM jobs WHERE state = ?");
  select.bind(1, server::job_state_name(state));
  select.step();
  return static_cast<std::uint64_t>(select.column_int(0));
}

}  // namespace fourpop::catalogue
