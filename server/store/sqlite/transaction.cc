#include "server/store/sqlite/transaction.h"

#include <utility>

namespace pumatune::store::sqlite {

absl::StatusOr<Transaction> Transaction::Begin(Database& db) {
  if (absl::Status status = db.Exec("BEGIN IMMEDIATE"); !status.ok()) return status;
  return Transaction(db);
}

Transaction::Transaction(Transaction&& other) noexcept : db_(std::exchange(other.db_, nullptr)) {}

Transaction::~Transaction() {
  // A failed ROLLBACK leaves nothing to do: SQLite rolls back itself when it cannot go on.
  if (db_ != nullptr) db_->Exec("ROLLBACK").IgnoreError();
}

absl::Status Transaction::Commit() {
  if (absl::Status status = db_->Exec("COMMIT"); !status.ok()) return status;
  db_ = nullptr;
  return absl::OkStatus();
}

}  // namespace pumatune::store::sqlite
