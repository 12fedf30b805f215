#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"
#include "pumatune/v1/ga.pb.h"
#include "pumatune/v1/job.pb.h"
#include "server/store/attempt_row.h"
#include "server/store/job_rows.h"
#include "server/store/sqlite/database.h"
#include "server/store/table_store.h"

namespace pumatune::store {

// A committed generation as stored: its record (stats and migrations) and every individual, by
// island then slot. What a job resumes from.
struct StoredGeneration {
  v1::GenerationRecord record;
  std::vector<v1::Individual> individuals;
};

// The GA history of a tuning job in the coordinator's SQLite history (SPEC 7 Storage; SCHEMA.md
// tables generations, individuals, migrations): each committed generation's island stats and
// search states, its individuals and its migrants, committed in one transaction with the job's
// events, the evaluation attempts that served it (WorkerStore's evaluation_attempts, through
// JobRows) and updated_at. A job's Job (JobStore::GetJob, ListJobs) carries its best individual
// and polish_from read from these tables.
//
// A GenerationStore belongs to a JobStore (JobStore::generations()) and works on its connection
// under its mutex, through JobRows for the job rows it shares: the file keeps one connection and
// one writer (SPEC 7).
//
// Thread safety: every method may be called from any thread; the JobStore's mutex serialises
// them with the JobStore's own and those of its other sub-stores.
//
// Errors: as JobStore's. NOT_FOUND for an unknown job or generation, INVALID_ARGUMENT for a
// malformed commit, FAILED_PRECONDITION for a commit into a job that is not RUNNING or out of
// order, ALREADY_EXISTS for a generation committed twice; a failed commit changes nothing. A
// storage fault on a commit is UNAVAILABLE and makes the JobStore unwritable (JobStore::writable)
// as one on any write does.
class GenerationStore : private TableStore {
 public:
  GenerationStore(const GenerationStore&) = delete;
  GenerationStore& operator=(const GenerationStore&) = delete;

  // In one transaction: the record's island stats (islands[i].island == i) and migrations, the
  // individuals (generation == record.generation, island < islands), and `events` (their kind,
  // message and state; the store numbers and stamps them). The generation must be the job's next:
  // 0, then the last committed + 1. ALREADY_EXISTS, changing nothing, for one committed before.
  // The evaluation attempts that led to it go into the same transaction. `events` come back
  // numbered (seq) and stamped (time) as stored. FAILED_PRECONDITION, changing nothing, unless
  // the job is RUNNING.
  absl::Status CommitGeneration(const v1::GenerationRecord& record,
                                absl::Span<const v1::Individual> individuals,
                                absl::Span<v1::JobEvent> events,
                                absl::Span<const AttemptRow> attempts = {});

  absl::StatusOr<StoredGeneration> LoadGeneration(int64_t job_id, int generation);

  // Every committed generation's record, in order.
  absl::StatusOr<std::vector<v1::GenerationRecord>> GetGenerations(int64_t job_id);

  // The lowest-fitness individual of every committed generation (ties: earliest generation, then
  // island, then slot); nullopt before generation 0 is committed.
  absl::StatusOr<std::optional<v1::Individual>> BestIndividual(int64_t job_id);

  // Nullopt before generation 0 is committed.
  absl::StatusOr<std::optional<int>> LastCommittedGeneration(int64_t job_id);

 private:
  friend class JobStore;  // which prepares and owns it, and reads the summary into its jobs

  GenerationStore(absl::Mutex* mu, sqlite::Database* db, JobRows* rows)
      : TableStore(mu, db, rows) {}

  // Prepares the generation statements on the connection: once, by JobStore::Open, before any
  // other method is called.
  absl::Status Prepare();

  // Fills job.polish_from (from the generations that hold a polish state, if any) and
  // job.best_genome and best_fitness (from the best individual, if any) of a job with a
  // committed generation.
  absl::Status ReadSummary(v1::Job& job) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  // The body of CommitGeneration, which takes the lock and passes its status to JobRows::Noted.
  absl::Status CommitGenerationLocked(const v1::GenerationRecord& record,
                                      absl::Span<const v1::Individual> individuals,
                                      absl::Span<v1::JobEvent> events,
                                      absl::Span<const AttemptRow> attempts)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The records of every committed generation, or of `generation` alone, in order.
  absl::StatusOr<std::vector<v1::GenerationRecord>> ReadGenerations(int64_t job_id,
                                                                    std::optional<int> generation)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
};

}  // namespace pumatune::store
