// What each store of the JobStore's tables shares (GenerationStore, PathStore, ResultStore,
// WorkerStore): the JobStore's mutex and connection, the JobStore as the JobRows they share, and
// the store's own prepared statements, indexed by its enum of queries. Their private base.
#pragma once

#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"
#include "server/store/job_rows.h"
#include "server/store/sqlite/database.h"
#include "server/store/sqlite/statement.h"

namespace pumatune::store {

class TableStore {
 protected:
  // `mu` and `db` are the JobStore's mutex and connection, `rows` the JobStore.
  TableStore(absl::Mutex* mu, sqlite::Database* db, JobRows* rows)
      : mu_(mu), db_(db), rows_(rows) {}
  ~TableStore() = default;
  TableStore(const TableStore&) = delete;
  TableStore& operator=(const TableStore&) = delete;

  // Prepares `sql`, in the order of the store's queries, on the connection: once, by
  // JobStore::Open, before any other call.
  absl::Status PrepareStatements(absl::Span<const std::string> sql) {
    absl::MutexLock lock(mu_);
    absl::StatusOr<std::vector<sqlite::Statement>> prepared =
        sqlite::Statement::PrepareAll(*db_, sql);
    if (!prepared.ok()) return prepared.status();
    statements_ = *std::move(prepared);
    return absl::OkStatus();
  }
  // The prepared statement of query `query` (the store's enum).
  sqlite::Statement& statement(int query) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return statements_[query];
  }

  absl::Mutex* const mu_;
  sqlite::Database* const db_ ABSL_PT_GUARDED_BY(mu_);
  JobRows* const rows_ ABSL_PT_GUARDED_BY(mu_);

 private:
  std::vector<sqlite::Statement> statements_ ABSL_GUARDED_BY(mu_);
};

}  // namespace pumatune::store
