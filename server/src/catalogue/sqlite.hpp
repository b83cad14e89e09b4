#pragma once
// A thin RAII layer over the SQLite C API: one Connection per thread of use, prepared Statements
// only (values are always bound, never spliced into SQL text).
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "job/job.hpp"

namespace fourpop::catalogue {

// A SQLite call that failed; `code` is the extended result code. Above the catalogue it is a
// server::StorageError, busy when SQLite said BUSY or LOCKED.
class DatabaseError : public server::StorageError {
 public:
  DatabaseError(int code, const std::string& message)
      : server::StorageError(message,
                             (code & 0xff) == SQLITE_BUSY || (code & 0xff) == SQLITE_LOCKED),
        code_(code) {}
  int code() const noexcept { return code_; }

 private:
  int code_;
};

class Statement;

class Connection {
 public:
  // Opens (creating if asked) the database file with foreign keys, WAL and a busy timeout.
  Connection(const std::string& path, bool create, int busy_timeout_ms);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  void execute(std::string_view sql);  // one or more statements without parameters
  Statement prepare(std::string_view sql);
  sqlite3* handle() const noexcept { return db_; }
  std::int64_t changes() const noexcept { return sqlite3_changes64(db_); }

 private:
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;

  // Parameters are 1-based like SQLite's. A non-finite double is stored as NULL (SQLite turns
  // NaN into NULL anyway; doing it here keeps infinities out of the catalogue as well).
  Statement& bind(int index, double value);
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, std::uint64_t value) {
    return bind(index, static_cast<std::int64_t>(value));
  }
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, unsigned value) {
    return bind(index, static_cast<std::int64_t>(value));
  }
  Statement& bind(int index, bool value) {
    return bind(index, static_cast<std::int64_t>(value ? 1 : 0));
  }
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  Statement& bind(int index, std::nullopt_t);
  Statement& bind(int index, const std::optional<std::string>& value) {
    return value ? bind(index, *value) : bind(index, std::nullopt);
  }

  // True while a row is available; false when done. Throws DatabaseError on failure.
  bool step();
  void run() {
    while (step()) {
    }
  }  // for statements without result rows
  void reset();

  bool is_null(int column) const;
  double column_double(int column) const;  // NULL reads as NaN
  std::int64_t column_int(int column) const;
  std::string column_text(int column) const;  // NULL reads as ""

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back if not committed (docs/toolchain.md: a deferred write
// transaction in WAL mode fails at once with "database is locked").
class WriteTransaction {
 public:
  explicit WriteTransaction(Connection& connection);
  ~WriteTransaction();
  void commit();

 private:
  Connection& connection_;
  bool done_ = false;
};

// A deferred read transaction: every statement inside sees one snapshot.
class ReadTransaction {
 public:
  explicit ReadTransaction(Connection& connection);
  ~ReadTransaction();

 private:
  Connection& connection_;
};

}  // namespace fourpop::catalogue
