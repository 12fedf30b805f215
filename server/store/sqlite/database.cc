#include "server/store/sqlite/database.h"

#include <sqlite3.h>

#include <utility>

#include "absl/strings/str_cat.h"
#include "server/store/sqlite/statement.h"
#include "server/store/sqlite/status.h"

namespace pumatune::store::sqlite {

absl::StatusOr<Database> Database::Open(const std::string& path, bool read_only) {
  sqlite3* db = nullptr;
  const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  Database database(db);  // Closes `db` on every path, even when the open failed.
  if (rc != SQLITE_OK) {
    if (db == nullptr) return SqliteError(rc, "open " + path, sqlite3_errstr(rc));
    return database.Error(rc, "open " + path);
  }
  sqlite3_extended_result_codes(db, 1);
  return database;
}

Database::Database(Database&& other) noexcept : db_(std::exchange(other.db_, nullptr)) {}

Database& Database::operator=(Database&& other) noexcept {
  std::swap(db_, other.db_);
  return *this;
}

Database::~Database() {
  // Every Statement is finalized before its Database, so close cannot fail with BUSY.
  if (db_ != nullptr) sqlite3_close(db_);
}

absl::Status Database::Exec(absl::string_view sql) {
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) return Error(rc, text);
  return absl::OkStatus();
}

absl::StatusOr<int64_t> Database::QueryInt64(absl::string_view sql) {
  absl::StatusOr<Statement> statement = Statement::Prepare(*this, sql);
  if (!statement.ok()) return statement.status();
  absl::StatusOr<bool> row = statement->Step();
  if (!row.ok()) return row.status();
  if (!*row) return SqliteInternal("a query returned no row", sql);
  return statement->ColumnInt64(0);
}

absl::StatusOr<std::string> Database::QueryText(absl::string_view sql) {
  absl::StatusOr<Statement> statement = Statement::Prepare(*this, sql);
  if (!statement.ok()) return statement.status();
  absl::StatusOr<bool> row = statement->Step();
  if (!row.ok()) return row.status();
  if (!*row) return SqliteInternal("a query returned no row", sql);
  return statement->ColumnText(0);
}

int64_t Database::LastInsertRowid() const { return sqlite3_last_insert_rowid(db_); }

absl::Status Database::Error(int rc, absl::string_view context) const {
  return SqliteError(rc, context, sqlite3_errmsg(db_));
}

}  // namespace pumatune::store::sqlite
