// Read-only SQL queries on the coordinator's SQLite file, for checking what it stored.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "absl/status/statusor.h"

namespace pumatune::integration {

// NULL, INTEGER, REAL, or TEXT and BLOB as bytes.
using Value = std::variant<std::monostate, int64_t, double, std::string>;
using Row = std::vector<Value>;

class Database {
 public:
  static absl::StatusOr<Database> OpenReadOnly(const std::string& path);

  absl::StatusOr<std::vector<Row>> Query(const std::string& sql) const;
  // The first column of the only row, as an integer (e.g. SELECT COUNT(*) ...).
  absl::StatusOr<int64_t> QueryInt(const std::string& sql) const;

 private:
  explicit Database(sqlite3* db) : db_(db, sqlite3_close) {}
  std::shared_ptr<sqlite3> db_;
};

// The doubles of a blob as the store writes them (8-byte little-endian IEEE 754).
std::vector<double> DoublesFromBlob(const std::string& blob);

}  // namespace pumatune::integration
