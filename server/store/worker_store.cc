// WorkerStore (worker_store.h): the workers and evaluation_attempts statements, a worker's row
// and the attempts of a commit.
#include "server/store/worker_store.h"

#include <string>
#include <utility>
#include <vector>

#include "server/store/sqlite/statement.h"

namespace pumatune::store {
namespace {

using sqlite::Statement;

enum WorkerQuery : int {
  kUpsertWorker,
  kInsertAttempt,
  kWorkerQueryCount,
};

}  // namespace

absl::Status WorkerStore::Prepare() {
  // In WorkerQuery order.
  const std::string sql[kWorkerQueryCount] = {
      // kUpsertWorker
      "INSERT INTO workers (id, address, threads, connected_at, last_seen) "
      "VALUES (?1, ?2, ?3, ?4, ?4) ON CONFLICT (id) DO UPDATE SET last_seen = ?4",
      // kInsertAttempt: a late answer replaces the row of the attempt it answers.
      "INSERT OR REPLACE INTO evaluation_attempts (job_id, task_id, attempt, worker_id, "
      "started_at, finished_at, outcome) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
  };
  return PrepareStatements(sql);
}

absl::Status WorkerStore::RecordWorker(const std::string& worker_id, const std::string& address,
                                       int threads, absl::Time time) {
  absl::MutexLock lock(mu_);
  return rows_->Noted(RecordWorkerLocked(worker_id, address, threads, time));
}

absl::Status WorkerStore::RecordWorkerLocked(const std::string& worker_id,
                                             const std::string& address, int threads,
                                             absl::Time time) {
  Statement& upsert = statement(kUpsertWorker);
  Statement::Scope scope(upsert);
  return upsert.BindText(1, worker_id)
      .BindText(2, address)
      .Bind(3, static_cast<int64_t>(threads))
      .Bind(4, absl::ToUnixMillis(time))
      .Run();
}

absl::Status WorkerStore::InsertAttempts(absl::Span<const AttemptRow> attempts) {
  for (const AttemptRow& a : attempts) {
    Statement& insert = statement(kInsertAttempt);
    Statement::Scope scope(insert);
    if (absl::Status status = insert.Bind(1, a.job_id)
                                  .Bind(2, static_cast<int64_t>(a.task_id))
                                  .Bind(3, static_cast<int64_t>(a.attempt))
                                  .BindText(4, a.worker_id)
                                  .Bind(5, absl::ToUnixMillis(a.started_at))
                                  .Bind(6, absl::ToUnixMillis(a.finished_at))
                                  .BindText(7, a.outcome)
                                  .Run();
        !status.ok()) {
      return status;
    }
  }
  return absl::OkStatus();
}

}  // namespace pumatune::store
