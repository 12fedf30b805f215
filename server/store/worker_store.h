#pragma once

#include <memory>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "server/store/attempt_row.h"
#include "server/store/job_rows.h"
#include "server/store/sqlite/database.h"
#include "server/store/table_store.h"

namespace pumatune::store {

// The workers and their work in the coordinator's SQLite history (SPEC 7 Storage; SCHEMA.md
// tables workers, evaluation_attempts): each worker that connected, and every dispatch of a
// candidate to one. The two are one store because an attempt names its worker (a foreign key
// into workers), and neither belongs to the GA's tables or the path tables: a worker serves no
// one job, and both a generation commit (GenerationStore) and a waypoint commit (PathStore) write
// the attempts that served them, inside their own transaction, through JobRows::EndCommit,
// which the JobStore passes on to InsertAttempts here.
//
// A WorkerStore belongs to a JobStore (JobStore::workers()) and works on its connection under its
// mutex: the file keeps one connection and one writer (SPEC 7).
//
// Thread safety: every method may be called from any thread; the JobStore's mutex serialises
// them with the JobStore's own and those of its other sub-stores.
//
// Errors: as JobStore's. A storage fault on RecordWorker is UNAVAILABLE and makes the JobStore
// unwritable (JobStore::writable) as one on any write does.
class WorkerStore : private TableStore {
 public:
  WorkerStore(const WorkerStore&) = delete;
  WorkerStore& operator=(const WorkerStore&) = delete;

  // A worker that connected at `time`, or was seen again then (last_seen).
  absl::Status RecordWorker(const std::string& worker_id, const std::string& address, int threads,
                            absl::Time time);

 private:
  friend class JobStore;  // which prepares and owns it, and inserts the attempts of commits

  WorkerStore(absl::Mutex* mu, sqlite::Database* db, JobRows* rows) : TableStore(mu, db, rows) {}

  // Prepares the worker statements on the connection: once, by JobStore::Open, before any other
  // method is called.
  absl::Status Prepare();

  // Stores `attempts` (a LATE row replaces the row of the attempt it answers), inside the
  // transaction of the commit they served; JobRows::EndCommit.
  absl::Status InsertAttempts(absl::Span<const AttemptRow> attempts)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  // The body of RecordWorker, which takes the lock and passes its status to JobRows::Noted.
  absl::Status RecordWorkerLocked(const std::string& worker_id, const std::string& address,
                                  int threads, absl::Time time) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
};

}  // namespace pumatune::store
