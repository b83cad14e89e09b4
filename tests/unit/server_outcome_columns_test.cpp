// The outcome column table (fourpop/api/outcome_columns.hpp) drives the catalogue's outcomes
// table, its INSERT, the query whitelist and the CSV export: every entry reaches each use it is
// marked for, and a new catalogue has the same schema as one brought forward by the migrations.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "catalogue/catalogue.hpp"
#include "catalogue/outcomes.hpp"
#include "catalogue/schema.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/api/outcome_columns.hpp"
#include "job/job_service.hpp"
#include "outcome_format.hpp"
#include "support/fixtures.hpp"

namespace fourpop::catalogue {
namespace {

using testing::TempDir;
using testing::tiny_spec;

// name, type, not null, default, primary key: what PRAGMA table_info says of each column.
using ColumnInfo = std::tuple<std::string, std::string, std::int64_t, std::string, std::int64_t>;

std::vector<ColumnInfo> table_info(Connection& connection, const std::string& table) {
  auto info = connection.prepare(
      "SELECT name, type, \"notnull\", coalesce(dflt_value, ''), pk "
      "FROM pragma_table_info(?) ORDER BY cid");
  info.bind(1, table);
  std::vector<ColumnInfo> columns;
  while (info.step())
    columns.emplace_back(info.column_text(0), info.column_text(1), info.column_int(2),
                         info.column_text(3), info.column_int(4));
  return columns;
}

std::vector<std::string> schema_objects(Connection& connection) {
  auto objects = connection.prepare(
      "SELECT type || ' ' || name || ' on ' || tbl_name FROM sqlite_schema "
      "WHERE name NOT LIKE 'sqlite_%' ORDER BY type, name");
  std::vector<std::string> names;
  while (objects.step()) names.push_back(objects.column_text(0));
  return names;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

TEST(OutcomeColumns, EveryStoredColumnIsInTheCreatedTableInOrderWithItsType) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  Connection raw(dir.file("c.db"), false, 1000);
  const auto created = table_info(raw, "outcomes");
  const auto& stored = stored_outcome_columns();
  ASSERT_EQ(created.size(), stored.size());
  for (std::size_t i = 0; i < stored.size(); ++i) {
    EXPECT_EQ(std::get<0>(created[i]), stored[i]->name);
    EXPECT_EQ(std::get<1>(created[i]), api::sql_type(stored[i]->kind)) << stored[i]->name;
    EXPECT_LE(stored[i]->since, kSchemaVersion) << stored[i]->name;
  }
}

TEST(OutcomeColumns, ANewCatalogueHasTheSchemaTheMigrationsBuild) {
  TempDir dir;
  Connection fresh(dir.file("fresh.db"), true, 1000);
  migrate(fresh);  // version 0 -> current in one step
  Connection stepped(dir.file("stepped.db"), true, 1000);
  for (int version = 1; version <= kSchemaVersion; ++version) migrate(stepped, version);
  EXPECT_EQ(schema_version(fresh), kSchemaVersion);
  EXPECT_EQ(schema_version(stepped), kSchemaVersion);
  EXPECT_EQ(schema_objects(fresh), schema_objects(stepped));
  for (const char* table :
       {"specs", "jobs", "events", "outcomes", "fragments", "provenance", "sweeps", "sweep_jobs"})
    EXPECT_EQ(table_info(fresh, table), table_info(stepped, table)) << table;
}

TEST(OutcomeColumns, QueryableColumnsAreInTheWhitelistAndExportedOnesInTheCsvHeader) {
  const auto filterable = filterable_fields();
  const auto sortable = sortable_fields();
  const auto header = client::outcome_csv_header();
  std::size_t exported = 0;
  for (const api::OutcomeColumn& column : api::outcome_columns()) {
    if (!column.query_name.empty()) {
      EXPECT_TRUE(contains(sortable, column.query_name)) << column.name;
      if (column.kind != api::ColumnKind::text) {
        EXPECT_TRUE(contains(filterable, column.query_name)) << column.name;
      }
    }
    if (!column.csv_name.empty()) {
      ++exported;
      EXPECT_TRUE(contains(header, column.csv_name)) << column.name;
    }
  }
  EXPECT_EQ(header.size(), exported);  // the header is the table's exported columns, no others
  EXPECT_EQ(std::set<std::string>(header.begin(), header.end()).size(), header.size());
}

TEST(OutcomeColumns, ASuccessStoresEveryColumnAsTheTableReadsIt) {
  TempDir dir;
  Catalogue catalogue(dir.file("c.db"));
  const auto spec = tiny_spec(3.0);
  catalogue.submit({server::new_job_record("job-a", spec, 0)}, "v-test", 10);
  ASSERT_TRUE(catalogue.claim_next());
  v1::Outcome outcome = api::to_proto(testing::stand_in_outcome(spec));
  outcome.mutable_provenance()->set_created_at("2026-01-02T03:04:05Z");
  catalogue.record_success("job-a", outcome);
  outcome.set_job_id("job-a");

  Connection raw(dir.file("c.db"), false, 1000);
  for (const api::OutcomeColumn* column : stored_outcome_columns()) {
    auto row = raw.prepare("SELECT " + column->name + " FROM outcomes WHERE job_id = 'job-a'");
    ASSERT_TRUE(row.step()) << column->name;
    const api::CellValue expected = column->get(outcome);
    if (const auto* number = std::get_if<double>(&expected))
      EXPECT_EQ(row.column_double(0), *number) << column->name;
    else if (const auto* count = std::get_if<std::int64_t>(&expected))
      EXPECT_EQ(row.column_int(0), *count) << column->name;
    else if (const auto* flag = std::get_if<bool>(&expected))
      EXPECT_EQ(row.column_int(0), *flag ? 1 : 0) << column->name;
    else if (const auto* text = std::get_if<std::string>(&expected))
      EXPECT_EQ(row.column_text(0), *text) << column->name;
    else
      EXPECT_TRUE(row.is_null(0)) << column->name;
  }
}

}  // namespace
}  // namespace fourpop::catalogue
