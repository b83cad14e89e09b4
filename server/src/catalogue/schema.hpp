#pragma once
// The catalogue's SQL schema, versioned with PRAGMA user_version and upgraded by forward
// migrations (schema.cpp holds the SQL).
#include "catalogue/sqlite.hpp"

namespace fourpop::catalogue {

inline constexpr int kSchemaVersion = 3;

int schema_version(Connection& connection);

// Applies the migrations from the database's version up to target_version in one write
// transaction; returns the version found. Refuses a database newer than this code.
int migrate(Connection& connection, int target_version = kSchemaVersion);

}  // namespace fourpop::catalogue
