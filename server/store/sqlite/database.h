#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

struct sqlite3;

namespace pumatune::store::sqlite {

// An open SQLite connection (SQLiteCpp's Database): closed in the destructor, move-only. Not
// safe for concurrent use: its owner serialises calls.
class Database {
 public:
  // Opens `path` read-write, creating it if missing; or, `read_only`, an existing file for reading.
  static absl::StatusOr<Database> Open(const std::string& path, bool read_only = false);

  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // Runs one or more ';'-separated statements that return no rows of interest.
  absl::Status Exec(absl::string_view sql);

  // The first column of the first row of `sql` (e.g. a PRAGMA), as an integer.
  absl::StatusOr<int64_t> QueryInt64(absl::string_view sql);
  // The same, as text.
  absl::StatusOr<std::string> QueryText(absl::string_view sql);

  // The rowid of the last successful INSERT on this connection.
  int64_t LastInsertRowid() const;

  // The connection's last error as a status, for `context` (a call that returned code `rc`).
  absl::Status Error(int rc, absl::string_view context) const;

  sqlite3* handle() const { return db_; }

 private:
  explicit Database(sqlite3* db) : db_(db) {}

  sqlite3* db_ = nullptr;
};

}  // namespace pumatune::store::sqlite
