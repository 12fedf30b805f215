#include "tests/integration/database.h"

#include <cstring>

#include "absl/strings/str_cat.h"

namespace pumatune::integration {

absl::StatusOr<Database> Database::OpenReadOnly(const std::string& path) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    return absl::InternalError(absl::StrCat("open ", path, ": ", message));
  }
  sqlite3_busy_timeout(db, 5000);
  return Database(db);
}

absl::StatusOr<std::vector<Row>> Database::Query(const std::string& sql) const {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &raw, nullptr) != SQLITE_OK) {
    return absl::InternalError(absl::StrCat(sql, ": ", sqlite3_errmsg(db_.get())));
  }
  std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> statement(raw, sqlite3_finalize);
  std::vector<Row> rows;
  int rc;
  while ((rc = sqlite3_step(raw)) == SQLITE_ROW) {
    Row row;
    for (int c = 0; c < sqlite3_column_count(raw); ++c) {
      switch (sqlite3_column_type(raw, c)) {
        case SQLITE_INTEGER:
          row.emplace_back(static_cast<int64_t>(sqlite3_column_int64(raw, c)));
          break;
        case SQLITE_FLOAT:
          row.emplace_back(sqlite3_column_double(raw, c));
          break;
        case SQLITE_NULL:
          row.emplace_back(std::monostate{});
          break;
        default: {
          const void* bytes = sqlite3_column_blob(raw, c);
          row.emplace_back(std::string(static_cast<const char*>(bytes),
                                       static_cast<size_t>(sqlite3_column_bytes(raw, c))));
        }
      }
    }
    rows.push_back(std::move(row));
  }
  if (rc != SQLITE_DONE) {
    return absl::InternalError(absl::StrCat(sql, ": ", sqlite3_errmsg(db_.get())));
  }
  return rows;
}

absl::StatusOr<int64_t> Database::QueryInt(const std::string& sql) const {
  absl::StatusOr<std::vector<Row>> rows = Query(sql);
  if (!rows.ok()) return rows.status();
  if (rows->size() != 1 || rows->front().empty() ||
      !std::holds_alternative<int64_t>(rows->front()[0])) {
    return absl::InternalError(absl::StrCat(sql, ": expected one integer"));
  }
  return std::get<int64_t>(rows->front()[0]);
}

std::vector<double> DoublesFromBlob(const std::string& blob) {
  std::vector<double> values(blob.size() / sizeof(double));
  std::memcpy(values.data(), blob.data(), values.size() * sizeof(double));
  return values;
}

}  // namespace pumatune::integration
