#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "pumatune/v1/job.pb.h"
#include "server/store/job_rows.h"
#include "server/store/sqlite/database.h"
#include "server/store/table_store.h"

namespace pumatune::store {

// Job.verification from the two fitnesses of a job_verifications row: their relative difference,
// verified within 1 %.
v1::Verification MakeVerification(double fitness, double fitness_verify);

// The checks of a succeeded MRAC tuning job's best in the coordinator's SQLite history (SPEC 7
// Storage; SCHEMA.md tables job_verifications, job_validations): its fitness again at tolerances
// 100 times tighter, and its runs on the validation set. Both are written before the job turns
// SUCCEEDED, and again by a restarted coordinator. A job's Job (JobStore::GetJob, ListJobs)
// carries its verification, which the jobs query reads with the job and MakeVerification judges.
//
// A ResultStore belongs to a JobStore (JobStore::results()) and works on its connection under its
// mutex, through JobRows for the job rows: the file keeps one connection and one writer (SPEC 7).
//
// Thread safety: every method may be called from any thread; the JobStore's mutex serialises
// them with the JobStore's own and those of its other sub-stores.
//
// Errors: as JobStore's. NOT_FOUND for an unknown job, DATA_LOSS for a stored validation row that
// does not parse; a failed write changes nothing. A storage fault on a write is UNAVAILABLE and
// makes the JobStore unwritable (JobStore::writable) as one on any write does.
class ResultStore : private TableStore {
 public:
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  // Stores (or replaces) the verification of a job's best: its fitness as found and at
  // tolerances 100 times tighter. Job.verification reads it back through MakeVerification.
  absl::Status RecordVerification(int64_t job_id, double fitness, double fitness_verify);

  // Stores (or replaces, in one transaction) the validation of a job's best, one row per run.
  absl::Status RecordValidation(int64_t job_id, const v1::Validation& validation);
  // Nullopt when none was recorded.
  absl::StatusOr<std::optional<v1::Validation>> GetValidation(int64_t job_id);

 private:
  friend class JobStore;  // which prepares and owns it

  ResultStore(absl::Mutex* mu, sqlite::Database* db, JobRows* rows) : TableStore(mu, db, rows) {}

  // Prepares the verification statement on the connection: once, by JobStore::Open, before any
  // other method is called. A validation is written once per job, so its statements are
  // prepared per call.
  absl::Status Prepare();

  // The bodies of the writes, which take the lock and pass their status to JobRows::Noted.
  absl::Status RecordVerificationLocked(int64_t job_id, double fitness, double fitness_verify)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status RecordValidationLocked(int64_t job_id, const v1::Validation& validation)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
};

}  // namespace pumatune::store
