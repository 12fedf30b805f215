#pragma once

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/store/sqlite/database.h"

namespace pumatune::store::sqlite {

// BEGIN IMMEDIATE ... COMMIT (SQLiteCpp's Transaction): the destructor rolls back unless Commit
// succeeded. IMMEDIATE takes the write lock up front, so a busy database fails at Begin (after
// busy_timeout) rather than half-way through.
class Transaction {
 public:
  static absl::StatusOr<Transaction> Begin(Database& db);

  Transaction(Transaction&& other) noexcept;
  Transaction& operator=(Transaction&&) = delete;
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();

  absl::Status Commit();

 private:
  explicit Transaction(Database& db) : db_(&db) {}

  Database* db_;  // Null once committed, rolled back or moved from.
};

}  // namespace pumatune::store::sqlite
