// The SQLite catalogue on real files: schema, migrations, CHECK constraints, dedup, queue order,
// the query whitelist, pagination and the integrity check.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "catalogue/catalogue.hpp"
#include "catalogue/schema.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/version.hpp"
#include "job/job_service.hpp"
#include "support/fixtures.hpp"

namespace fourpop::catalogue {
namespace {

using server::JobState;
using testing::TempDir;
using testing::tiny_spec;

NewJob new_job(const std::string& id, const CollisionSpec& spec, int priority = 0) {
  return server::new_job_record(id, spec, priority);
}

v1::Outcome stand_in_message(const CollisionSpec& spec) {
  return api::to_proto(testing::stand_in_outcome(spec));
}

// Submits one job with the given velocity, runs it to SUCCEEDED with a stand-in outcome.
std::string add_succeeded(Catalogue& catalogue, const std::string& id, double velocity) {
  catalogue.submit({new_job(id, tiny_spec(velocity))}, "v-test", 1000);
  auto claimed = catalogue.claim_next();
  EXPECT_TRUE(claimed);
  EXPECT_EQ(claimed->id, id);
  catalogue.record_success(id, stand_in_message(tiny_spec(velocity)));
  return id;
}

TEST(ServerCatalogue, FreshDatabaseHasCurrentSchemaStrictTablesAndWal) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  Connection raw(dir.file("c.db"), false, 1000);
  EXPECT_EQ(schema_version(raw), kSchemaVersion);
  auto mode = raw.prepare("PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.column_text(0), "wal");
  std::set<std::string> strict;
  auto tables =
      raw.prepare("SELECT name FROM pragma_table_list WHERE schema = 'main' AND strict = 1");
  while (tables.step()) strict.insert(tables.column_text(0));
  for (const char* table :
       {"specs", "jobs", "events", "outcomes", "fragments", "provenance", "sweeps", "sweep_jobs"})
    EXPECT_TRUE(strict.count(table)) << table << " is not a STRICT table";
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerCatalogue, MigratesVersionOneSweepsIntoSweepRecords) {
  TempDir dir;
  const std::string path = dir.file("old.db");
  {
    Connection raw(path, true, 1000);
    migrate(raw, 1);
    EXPECT_EQ(schema_version(raw), 1);
    const auto spec = tiny_spec(2.0);
    auto insert_spec = raw.prepare(
        "INSERT INTO specs (canonical_spec, spec_json, target_radius_m, target_filling_factor, "
        "projectile_radius_m, projectile_filling_factor, velocity_mps, impact_parameter_m, "
        "lattice_spacing_m, end_time_s, material_preset) VALUES (?, ?, 0.03, 0.35, 0.015, 0.35, 2, "
        "0, 0.005, 0.002, 'p')");
    insert_spec.bind(1, api::canonical_spec_json(spec))
        .bind(2, api::to_json(api::to_proto(spec), false));
    insert_spec.run();
    raw.execute(
        "INSERT INTO jobs (id, spec_id, code_version, state, sweep_id, created_at) VALUES "
        "('a', 1, 'v', 'QUEUED', 'sw', '2026-01-01T00:00:00.000Z'), "
        "('b', 1, 'v', 'QUEUED', 'sw', '2026-01-01T00:00:01.000Z'), "
        "('c', 1, 'v', 'QUEUED', NULL, '2026-01-01T00:00:02.000Z');"
        "INSERT INTO events (job_id, at, to_state, reason) VALUES ('a', 't', 'QUEUED', 's'), "
        "('b', 't', 'QUEUED', 's'), ('c', 't', 'QUEUED', 's');");
  }
  Catalogue catalogue(path);  // migrates 1 -> current
  Connection raw(path, false, 1000);
  EXPECT_EQ(schema_version(raw), kSchemaVersion);
  auto points = raw.prepare("SELECT points FROM sweeps WHERE id = 'sw'");
  ASSERT_TRUE(points.step());
  EXPECT_EQ(points.column_int(0), 2);
  const auto listed = catalogue.list_jobs({{}, "sw", 0, ""});
  ASSERT_EQ(listed.jobs.size(), 2u);
  EXPECT_EQ(listed.jobs[0].id, "a");
  EXPECT_EQ(listed.jobs[1].id, "b");
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerCatalogue, MigratesVersionTwoOutcomesIntoSettledColumns) {
  // A version-2 catalogue with one finished job, its outcome, a fragment and provenance. The
  // migration rebuilds outcomes (a CHECK changes), fragments and provenance with foreign keys on.
  TempDir dir;
  const std::string path = dir.file("v2.db");
  {
    Connection raw(path, true, 1000);
    migrate(raw, 2);
    const auto spec = tiny_spec(2.0);
    auto insert_spec = raw.prepare(
        "INSERT INTO specs (canonical_spec, spec_json, target_radius_m, target_filling_factor, "
        "projectile_radius_m, projectile_filling_factor, velocity_mps, impact_parameter_m, "
        "lattice_spacing_m, end_time_s, material_preset) VALUES (?, ?, 0.03, 0.35, 0.015, 0.35, 2, "
        "0, 0.005, 0.002, 'p')");
    insert_spec.bind(1, api::canonical_spec_json(spec))
        .bind(2, api::to_json(api::to_proto(spec), false));
    insert_spec.run();
    raw.execute(
        "INSERT INTO jobs (id, spec_id, code_version, state, created_at, started_at, finished_at, "
        "attempts) "
        "VALUES ('old', 1, 'v', 'SUCCEEDED', 't0', 't1', 't2', 1);"
        "INSERT INTO events (job_id, at, to_state, reason) VALUES ('old', 't0', 'QUEUED', 's'), "
        "('old', 't2', 'SUCCEEDED', 'finished');"
        "INSERT INTO outcomes (job_id, largest_mass_kg, largest_particles, largest_fragments, "
        "second_mass_kg, second_particles, second_fragments, power_law_mass_kg, "
        "power_law_particles, "
        "power_law_fragments, sub_resolution_mass_kg, sub_resolution_particles, "
        "sub_resolution_fragments, "
        "fit_points, fit_valid, broad_class, guttler_type, transition, classification_reason, "
        "removed_mass_kg, target_mass_kg, projectile_mass_kg, target_particles, "
        "projectile_particles, "
        "steps, rejected_steps, final_particles, removed_particles, threads, outcome_json, "
        "created_at) "
        "VALUES ('old', 1, 10, 1, 0.5, 5, 1, 0, 0, 0, 0, 0, 0, 0, 0, 'BOUNCING', 'B1', 0, 'r', 0, "
        "1, "
        "0.5, 10, 5, 100, 0, 15, 0, 1, '{}', 't2');"
        "INSERT INTO fragments (job_id, rank, mass_kg, particles) VALUES ('old', 0, 1, 10), "
        "('old', 1, 0.5, 5);"
        "INSERT INTO provenance (job_id, code_version, material_preset, material_json, "
        "numerics_json, "
        "choices_json, canonical_spec, created_at) VALUES ('old', 'v', 'p', '{}', '{}', '{}', "
        "'{}', 't2');");
  }
  Catalogue catalogue(path);  // migrates 2 -> 3 -> the current version
  {
    Connection raw(path, false, 1000);
    EXPECT_EQ(schema_version(raw), kSchemaVersion);
    auto row = raw.prepare(
        "SELECT settled, stop_reason, not_settled_reason, broad_class, largest_particles, "
        "(SELECT count(*) FROM fragments WHERE job_id = 'old'), "
        "(SELECT count(*) FROM provenance WHERE job_id = 'old') FROM outcomes WHERE job_id = "
        "'old'");
    ASSERT_TRUE(row.step());
    EXPECT_EQ(row.column_int(0), 0);  // ran to its end time unchecked: not known to be settled
    EXPECT_EQ(row.column_text(1), "STOP_CAP_REACHED");
    EXPECT_EQ(row.column_text(2), "NOT_SETTLED_REASON_UNSPECIFIED");
    EXPECT_EQ(row.column_text(3), "BOUNCING");  // kept as recorded
    EXPECT_EQ(row.column_int(4), 10);
    EXPECT_EQ(row.column_int(5), 2);
    EXPECT_EQ(row.column_int(6), 1);
    auto indexes = raw.prepare(
        "SELECT count(*) FROM sqlite_schema WHERE type = 'index' AND name IN "
        "('outcomes_class', 'outcomes_kappa', 'fragments_mass', 'outcomes_settled')");
    ASSERT_TRUE(indexes.step());
    EXPECT_EQ(indexes.column_int(0), 4);
  }
  const auto report = catalogue.check_integrity();
  EXPECT_TRUE(report.ok()) << (report.problems.empty() ? "" : report.problems.front());
  // The rebuilt table takes the new class and the settled columns.
  catalogue.submit({new_job("new", tiny_spec(3.0))}, "v", 10);
  ASSERT_TRUE(catalogue.claim_next());
  v1::Outcome unresolved = stand_in_message(tiny_spec(3.0));
  unresolved.mutable_classification()->set_broad(v1::UNRESOLVED);
  unresolved.set_stop_reason(v1::STOP_CAP_REACHED);
  unresolved.set_not_settled_reason(v1::IN_CONTACT_RECEDING);
  catalogue.record_success("new", unresolved);
  Connection raw(path, false, 1000);
  auto row = raw.prepare(
      "SELECT broad_class, settled, not_settled_reason FROM outcomes WHERE job_id = 'new'");
  ASSERT_TRUE(row.step());
  EXPECT_EQ(row.column_text(0), "UNRESOLVED");
  EXPECT_EQ(row.column_int(1), 0);
  EXPECT_EQ(row.column_text(2), "IN_CONTACT_RECEDING");
}

TEST(ServerCatalogue, SettledIsAFilterableColumn) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  for (const auto& [id, velocity, settled] :
       {std::tuple{"s1", 1.0, true}, std::tuple{"u1", 2.0, false}, std::tuple{"s2", 3.0, true}}) {
    catalogue.submit({new_job(id, tiny_spec(velocity))}, "v", 10);
    ASSERT_TRUE(catalogue.claim_next());
    v1::Outcome o = stand_in_message(tiny_spec(velocity));
    o.set_settled(settled);
    o.set_settled_time_s(settled ? 0.05 : 0.0);
    o.set_stop_reason(settled ? v1::STOP_SETTLED : v1::STOP_CAP_REACHED);
    if (!settled) {
      o.set_not_settled_reason(v1::IN_CONTACT_RECEDING);
      o.mutable_classification()->set_broad(v1::UNRESOLVED);
    }
    catalogue.record_success(id, o);
  }
  CatalogueQuery settled;
  settled.ranges = {{"settled", 1.0, 1.0}};
  const auto page = catalogue.query(settled);
  ASSERT_EQ(page.total, 2u);
  EXPECT_EQ(page.entries[0].job.id, "s1");
  EXPECT_EQ(page.entries[1].job.id, "s2");
  CatalogueQuery unresolved;
  unresolved.broad = {"UNRESOLVED"};
  const auto open = catalogue.query(unresolved);
  ASSERT_EQ(open.total, 1u);
  EXPECT_EQ(open.entries[0].job.id, "u1");
  // A row claiming to be settled with another stop reason is refused by the schema.
  catalogue.submit({new_job("bad", tiny_spec(4.0))}, "v", 10);
  ASSERT_TRUE(catalogue.claim_next());
  v1::Outcome bad = stand_in_message(tiny_spec(4.0));
  bad.set_settled(true);
  bad.set_stop_reason(v1::STOP_CAP_REACHED);
  EXPECT_THROW(catalogue.record_success("bad", bad), DatabaseError);
}

TEST(ServerCatalogue, RefusesADatabaseFromANewerSchema) {
  TempDir dir;
  {
    Connection raw(dir.file("new.db"), true, 1000);
    raw.execute("PRAGMA user_version = 99");
  }
  EXPECT_THROW(Catalogue(dir.file("new.db")), DatabaseError);
}

TEST(ServerCatalogue, CheckConstraintsRefuseImpossibleRows) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  catalogue.submit({new_job("j1", tiny_spec())}, "v", 10);
  Connection raw(dir.file("c.db"), false, 1000);
  // unknown state
  EXPECT_THROW(raw.execute("UPDATE jobs SET state = 'DONE' WHERE id = 'j1'"), DatabaseError);
  // a finished state without a finish time
  EXPECT_THROW(raw.execute("UPDATE jobs SET state = 'SUCCEEDED' WHERE id = 'j1'"), DatabaseError);
  // FAILED without an error
  EXPECT_THROW(raw.execute("UPDATE jobs SET state = 'FAILED', finished_at = 't' WHERE id = 'j1'"),
               DatabaseError);
  // STRICT: text in a REAL column
  EXPECT_THROW(raw.execute("UPDATE specs SET velocity_mps = 'fast'"), DatabaseError);
  // negative radius
  EXPECT_THROW(raw.execute("UPDATE specs SET target_radius_m = -1"), DatabaseError);
  // events only name real states, fragments only exist for outcomes
  EXPECT_THROW(
      raw.execute(
          "INSERT INTO events (job_id, at, to_state, reason) VALUES ('j1', 't', 'LOST', 'x')"),
      DatabaseError);
  EXPECT_THROW(
      raw.execute(
          "INSERT INTO fragments (job_id, rank, mass_kg, particles) VALUES ('j1', 0, 1, 2)"),
      DatabaseError);
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerCatalogue, AnOutcomeOutOfRangeIsRefusedAndNothingIsWritten) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  catalogue.submit({new_job("j1", tiny_spec())}, "v", 10);
  ASSERT_TRUE(catalogue.claim_next());
  auto message = stand_in_message(tiny_spec());
  message.mutable_largest()->set_mass_kg(-1.0);
  EXPECT_THROW(catalogue.record_success("j1", message), DatabaseError);
  EXPECT_EQ(catalogue.get_job("j1").state, JobState::running);
  EXPECT_THROW(catalogue.outcome_json("j1"), server::NotFound);
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerCatalogue, IdenticalSpecIsADuplicateUnlessTheEarlierJobFailedOrWasCancelled) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  const auto first = catalogue.submit({new_job("j1", tiny_spec())}, "v1", 10).front();
  EXPECT_FALSE(first.duplicate);
  const auto again = catalogue.submit({new_job("j2", tiny_spec())}, "v1", 10).front();
  EXPECT_TRUE(again.duplicate);
  EXPECT_EQ(again.job.id, "j1");
  // another code version is another run
  const auto other_code = catalogue.submit({new_job("j3", tiny_spec())}, "v2", 10).front();
  EXPECT_FALSE(other_code.duplicate);
  // a cancelled job does not block a resubmission
  EXPECT_TRUE(catalogue.record_cancelled("j1", "test"));
  const auto after_cancel = catalogue.submit({new_job("j4", tiny_spec())}, "v1", 10).front();
  EXPECT_FALSE(after_cancel.duplicate);
  EXPECT_EQ(after_cancel.job.id, "j4");
  EXPECT_EQ(catalogue.get_job("j1").state, JobState::cancelled);
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerCatalogue, QueueCapIsAllOrNothing) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  catalogue.submit({new_job("a", tiny_spec(1)), new_job("b", tiny_spec(2))}, "v", 3);
  EXPECT_THROW(catalogue.submit({new_job("c", tiny_spec(3)), new_job("d", tiny_spec(4))}, "v", 3),
               server::ResourceExhausted);
  EXPECT_EQ(catalogue.count_jobs(JobState::queued), 2u);
  EXPECT_FALSE(catalogue.find_job("c"));
}

TEST(ServerCatalogue, ClaimsByPriorityThenSubmissionOrderAndRecordsEveryTransition) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  catalogue.submit({new_job("low", tiny_spec(1), 0)}, "v", 10);
  catalogue.submit({new_job("high-1", tiny_spec(2), 5)}, "v", 10);
  catalogue.submit({new_job("high-2", tiny_spec(3), 5)}, "v", 10);
  catalogue.submit({new_job("mid", tiny_spec(4), 1)}, "v", 10);
  std::vector<std::string> order;
  while (auto job = catalogue.claim_next()) order.push_back(job->id);
  EXPECT_EQ(order, (std::vector<std::string>{"high-1", "high-2", "mid", "low"}));

  EXPECT_EQ(catalogue.requeue_running("restart"), 4);
  const auto events = catalogue.events("mid");
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].to, JobState::queued);
  EXPECT_FALSE(events[0].from);
  EXPECT_EQ(events[1].to, JobState::running);
  EXPECT_EQ(events[2].from, JobState::running);
  EXPECT_EQ(events[2].to, JobState::queued);
  EXPECT_EQ(events[2].reason, "restart");
  const auto job = catalogue.claim_next();
  ASSERT_TRUE(job);
  EXPECT_EQ(job->id, "high-1");
  EXPECT_EQ(job->attempts, 2u);
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerCatalogue, SuccessStoresOutcomeFragmentsAndProvenanceTogether) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  add_succeeded(catalogue, "j1", 3.0);
  const Job job = catalogue.get_job("j1");
  EXPECT_EQ(job.state, JobState::succeeded);
  EXPECT_FALSE(job.finished_at.empty());
  v1::Outcome stored;
  ASSERT_TRUE(
      google::protobuf::util::JsonStringToMessage(catalogue.outcome_json("j1"), &stored).ok());
  EXPECT_EQ(stored.job_id(), "j1");
  EXPECT_DOUBLE_EQ(stored.largest().mass_kg(), 0.07);
  EXPECT_EQ(stored.fragments_size(), 2);
  Connection raw(dir.file("c.db"), false, 1000);
  auto fragments = raw.prepare("SELECT count(*) FROM fragments WHERE job_id = 'j1'");
  fragments.step();
  EXPECT_EQ(fragments.column_int(0), 2);
  auto provenance = raw.prepare("SELECT code_version FROM provenance WHERE job_id = 'j1'");
  ASSERT_TRUE(provenance.step());
  EXPECT_EQ(provenance.column_text(0), code_version());
  // a second outcome for the same job is refused: the job is no longer RUNNING
  EXPECT_THROW(catalogue.record_success("j1", stand_in_message(tiny_spec(3.0))),
               server::FailedPrecondition);
  EXPECT_TRUE(catalogue.check_integrity().ok());
}

TEST(ServerCatalogue, QueriesFilterOnWhitelistedColumnsSortAndPage) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  for (int i = 1; i <= 7; ++i) add_succeeded(catalogue, "j" + std::to_string(i), double(i));
  catalogue.submit({new_job("queued", tiny_spec(50))}, "v-test", 100);

  CatalogueQuery query;
  query.ranges = {{"velocity_mps", 2.0, 6.0}};
  query.order_by = "kappa";
  query.descending = true;
  query.page_size = 2;
  std::vector<std::string> ids;
  std::uint64_t total = 0;
  do {
    const auto page = catalogue.query(query);
    total = page.total;
    for (const auto& entry : page.entries) {
      ids.push_back(entry.job.id);
      EXPECT_FALSE(entry.outcome_json.empty());
    }
    query.page_token = page.next_page_token;
  } while (!query.page_token.empty());
  EXPECT_EQ(total, 5u);
  EXPECT_EQ(ids, (std::vector<std::string>{"j6", "j5", "j4", "j3", "j2"}));

  CatalogueQuery by_class;
  by_class.broad = {"FRAGMENTATION"};
  by_class.ranges = {{"m1", 0.069, std::nullopt}};
  EXPECT_EQ(catalogue.query(by_class).total,
            2u);  // velocities 6 and 7 are the stand-in's fragmentation

  CatalogueQuery queued;
  queued.states = {JobState::queued};
  const auto queued_result = catalogue.query(queued);
  ASSERT_EQ(queued_result.entries.size(), 1u);
  EXPECT_TRUE(queued_result.entries[0].outcome_json.empty());
}

TEST(ServerCatalogue, RefusesFieldsOutsideTheWhitelistAndForeignPageTokens) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  for (int i = 1; i <= 3; ++i) add_succeeded(catalogue, "j" + std::to_string(i), double(i));
  CatalogueQuery injection;
  injection.ranges = {{"velocity_mps) OR 1=1 --", 0.0, 1.0}};
  try {
    catalogue.query(injection);
    FAIL() << "an unlisted field was accepted";
  } catch (const server::InvalidArgument& error) {
    EXPECT_EQ(error.field(), "filters[0].field");
  }
  CatalogueQuery outcome_json_column;
  outcome_json_column.ranges = {{"outcome_json", 0.0, 1.0}};
  EXPECT_THROW(catalogue.query(outcome_json_column), server::InvalidArgument);
  CatalogueQuery sort;
  sort.order_by = "j.id; DROP TABLE jobs";
  EXPECT_THROW(catalogue.query(sort), server::InvalidArgument);

  CatalogueQuery paged;
  paged.page_size = 1;
  const auto first = catalogue.query(paged);
  ASSERT_FALSE(first.next_page_token.empty());
  CatalogueQuery other = paged;
  other.ranges = {{"velocity_mps", 0.0, 10.0}};
  other.page_token = first.next_page_token;
  EXPECT_THROW(catalogue.query(other), server::InvalidArgument);
  paged.page_token = "garbage";
  EXPECT_THROW(catalogue.query(paged), server::InvalidArgument);
  EXPECT_THROW(catalogue.list_jobs({{}, "", 0, "p1.zz"}), server::InvalidArgument);
  EXPECT_THROW(catalogue.list_jobs({{}, "", 5000, ""}), server::InvalidArgument);
  EXPECT_EQ(catalogue.count_jobs(JobState::succeeded), 3u);  // nothing was dropped
}

TEST(ServerCatalogue, IntegrityCheckFindsASucceededJobWithoutOutcome) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  add_succeeded(catalogue, "ok", 1.0);
  catalogue.submit({new_job("broken", tiny_spec(2.0))}, "v-test", 10);
  EXPECT_TRUE(catalogue.check_integrity().ok());
  Connection raw(dir.file("c.db"), false, 1000);
  raw.execute("UPDATE jobs SET state = 'SUCCEEDED', finished_at = 't' WHERE id = 'broken'");
  const auto report = catalogue.check_integrity();
  ASSERT_FALSE(report.ok());
  bool named = false;
  for (const auto& problem : report.problems) named |= problem.find("broken") != std::string::npos;
  EXPECT_TRUE(named);
}

}  // namespace
}  // namespace fourpop::catalogue
