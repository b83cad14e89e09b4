#pragma once
// The catalogue's SQL schema, versioned with PRAGMA user_version: a new catalogue is created at
// the current version, an older one upgraded by forward migrations (schema.cpp holds the SQL; the
// outcomes table comes from the outcome column table, catalogue/outcomes.hpp).
#include <string>

#include "catalogue/sqlite.hpp"

namespace fourpop::catalogue {

// A new outcome column raises this to its `since` (fourpop/api/outcome_columns.hpp). Version 4
// added the table slurm_batches (schema.cpp).
inline constexpr int kSchemaVersion = 4;

int schema_version(Connection& connection);

// The whole schema at kSchemaVersion, as a new catalogue is created.
std::string current_schema_sql();

// A new database (version 0) migrated to kSchemaVersion is created from current_schema_sql();
// otherwise applies the migrations from the database's version up to target_version in one write
// transaction; returns the version found. Refuses a database newer than this code.
int migrate(Connection& connection, int target_version = kSchemaVersion);

}  // namespace fourpop::catalogue
