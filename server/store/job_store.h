#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "pumatune/v1/ga.pb.h"
#include "pumatune/v1/job.pb.h"
#include "server/store/attempt_row.h"
#include "server/store/path_store.h"
#include "server/store/sqlite/database.h"
#include "server/store/sqlite/statement.h"

namespace pumatune::store {

// Job.verification from the two fitnesses: their relative difference, verified within 1 %.
v1::Verification MakeVerification(double fitness, double fitness_verify);

struct JobFilter {
  v1::JobState state = v1::JOB_STATE_UNSPECIFIED;  // UNSPECIFIED: any state.
  std::string name;                                // Empty: any name; otherwise the exact name.
};

struct PageRequest {
  int page_size = 0;       // 0: 50; at most 1000.
  std::string page_token;  // From JobPage::next_page_token; empty: the first page.
};

struct JobPage {
  std::vector<v1::Job> jobs;    // Newest first.
  std::string next_page_token;  // Empty on the last page.
};

// A committed generation as stored: its record (stats and migrations) and every individual, by
// island then slot. What a job resumes from.
struct StoredGeneration {
  v1::GenerationRecord record;
  std::vector<v1::Individual> individuals;
};

// The connection's settings, as SQLite reports them.
struct StoreSettings {
  std::string journal_mode;  // "wal".
  bool foreign_keys = false;
  int64_t busy_timeout_ms = 0;
  int64_t user_version = 0;  // kSchemaVersion.
};

// The coordinator's SQLite history (SPEC 7 Storage; SCHEMA.md): jobs, their events, and each
// generation's stats, individuals and migrations; a path job's waypoints and track through
// paths() (path_store.h), on the same connection. WAL mode, foreign keys on, busy_timeout 5 s,
// synchronous NORMAL (a committed generation survives the process being killed; a power cut may
// lose the last few).
//
// Thread safety: every method may be called from any thread; a mutex inside serialises them, and
// those of paths(), on the one connection, which owns its prepared statements. A JobStore must be
// the file's only writer (SPEC 7: one writer); readers such as the sqlite3 shell may open the file
// meanwhile.
//
// Errors: NOT_FOUND for an unknown job or generation, INVALID_ARGUMENT for malformed input,
// FAILED_PRECONDITION for a forbidden state transition, ALREADY_EXISTS for a generation
// committed twice; SQLite failures carry their code (sqlite::SqliteCode) and never the SQL text. A
// failed write changes nothing. A storage fault (sqlite::IsStorageFault: disk full, read-only,
// I/O error) is UNAVAILABLE and makes writable() false until ProbeWrite succeeds, whether the write
// was the JobStore's or its PathStore's.
class JobStore final : private PathStore::Jobs {
 public:
  // Opens or creates `path` and applies the migrations it lacks (schema.h). DATA_LOSS for a file
  // that fails PRAGMA quick_check.
  static absl::StatusOr<std::unique_ptr<JobStore>> Open(const std::string& path);

  // Free bytes beside the file that ProbeWrite asks for after SQLITE_FULL.
  static constexpr uint64_t kMinFreeBytes = 4 << 20;

  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;
  ~JobStore();

  // Stores a QUEUED job and its first event, in one transaction; returns its id (1, 2, ...). With
  // a `request_id` (idempotent submission) a second call returns the first call's job, `existed`
  // set, or ALREADY_EXISTS if that job has another spec.
  absl::StatusOr<int64_t> CreateJob(const v1::JobSpec& spec, const std::string& request_id = "",
                                    bool* existed = nullptr);
  // The job that request `request_id` created, if any; ALREADY_EXISTS if it was created with
  // another spec than `spec`.
  absl::StatusOr<std::optional<int64_t>> JobOfRequest(const std::string& request_id,
                                                      const v1::JobSpec& spec);

  absl::StatusOr<v1::Job> GetJob(int64_t job_id);

  // QUEUED -> RUNNING | FAILED | CANCELLED, RUNNING -> SUCCEEDED | FAILED | CANCELLED, with a
  // STATE event carrying `reason`; FAILED_PRECONDITION for any other transition.
  // `stored`, when given, receives the event as stored (numbered and stamped).
  absl::Status SetState(int64_t job_id, v1::JobState state, absl::string_view reason,
                        v1::JobEvent* stored = nullptr);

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

  // A worker that connected at `time`, or was seen again then (last_seen).
  absl::Status RecordWorker(const std::string& worker_id, const std::string& address, int threads,
                            absl::Time time);

  // The lowest-fitness individual of every committed generation (ties: earliest generation, then
  // island, then slot); nullopt before generation 0 is committed.
  absl::StatusOr<std::optional<v1::Individual>> BestIndividual(int64_t job_id);

  // Stores (or replaces) the verification of a job's best: its fitness as found and at
  // tolerances 100 times tighter. Job.verification reads it back through MakeVerification.
  absl::Status RecordVerification(int64_t job_id, double fitness, double fitness_verify);

  // Stores (or replaces, in one transaction) the validation of a job's best, one row per run
  // (validation_records.cc).
  absl::Status RecordValidation(int64_t job_id, const v1::Validation& validation);
  // Nullopt when none was recorded.
  absl::StatusOr<std::optional<v1::Validation>> GetValidation(int64_t job_id);

  // Nullopt before generation 0 is committed.
  absl::StatusOr<std::optional<int>> LastCommittedGeneration(int64_t job_id);

  absl::StatusOr<StoredGeneration> LoadGeneration(int64_t job_id, int generation);

  // A job whose row does not decode is listed with Job.damage set (GetJob on it is DATA_LOSS).
  absl::StatusOr<JobPage> ListJobs(const JobFilter& filter, const PageRequest& page);

  // Every committed generation's record, in order.
  absl::StatusOr<std::vector<v1::GenerationRecord>> GetGenerations(int64_t job_id);

  // The QUEUED and RUNNING jobs, oldest first: what a restarted coordinator resumes.
  absl::StatusOr<std::vector<v1::Job>> UnfinishedJobs();

  // The job's last `limit` events, oldest first: kind, time, message and state (a generation's
  // record is not kept with its event). NOT_FOUND for an unknown job.
  absl::StatusOr<std::vector<v1::JobEvent>> RecentEvents(int64_t job_id, int limit);

  // How many jobs the store holds in each state, indexed by v1::JobState's number.
  absl::StatusOr<std::array<int64_t, 6>> CountJobsByState();

  absl::StatusOr<StoreSettings> Settings();

  // False since a write failed with a storage fault, until ProbeWrite succeeds (store_writes.cc).
  bool writable() const;
  // The storage fault that made the store unwritable; OK while it is writable.
  absl::Status write_fault();
  // Tries the smallest write; on success the store is writable again. After a full disk it also
  // needs kMinFreeBytes free beside the file: a failed commit leaves its WAL frames allocated,
  // and a one-page write would fit in them while the disk is still full.
  absl::Status ProbeWrite();
  // A storage fault that a caller met on a read (a write notes its own): the store counts as
  // unwritable until ProbeWrite succeeds. Other statuses are ignored.
  void ReportFault(const absl::Status& status);

  // The path-job half (SPEC 6; path_store.h): waypoints, their GA history and the tracked path.
  // A path job's Job carries its PathSummary.
  PathStore& paths() { return paths_; }

 private:
  struct Statements;

  JobStore(std::string path, sqlite::Database db, std::unique_ptr<Statements> statements);

  // The bodies of the public writes, which take the lock and pass their status to Noted.
  absl::StatusOr<int64_t> CreateJobLocked(const v1::JobSpec& spec, const std::string& request_id,
                                          bool* existed) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status SetStateLocked(int64_t job_id, v1::JobState state, absl::string_view reason,
                              v1::JobEvent* stored) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status CommitGenerationLocked(const v1::GenerationRecord& record,
                                      absl::Span<const v1::Individual> individuals,
                                      absl::Span<v1::JobEvent> events,
                                      absl::Span<const AttemptRow> attempts)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status RecordWorkerLocked(const std::string& worker_id, const std::string& address,
                                  int threads, absl::Time time) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status RecordVerificationLocked(int64_t job_id, double fitness, double fitness_verify)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status RecordValidationLocked(int64_t job_id, const v1::Validation& validation)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Returns `status`; a storage fault makes the store unwritable and is logged once.
  absl::Status Noted(absl::Status status) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) override;

  absl::StatusOr<v1::Job> ReadJob(sqlite::Statement& row) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Sets job.polish_from from the generations that hold a polish state, if any.
  absl::Status ReadPolishFrom(v1::Job& job) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The rows' jobs; a row that does not decode (DATA_LOSS) gives a DamagedJob.
  absl::StatusOr<std::vector<v1::Job>> ReadJobs(sqlite::Statement& rows, int limit)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // What can be read of a job row that ReadJob refused with `damage`, which Job.damage tells.
  static v1::Job DamagedJob(sqlite::Statement& row, const absl::Status& damage);
  absl::StatusOr<v1::JobState> StateOf(int64_t job_id) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // FAILED_PRECONDITION unless the job is RUNNING: a commit into a job that another coordinator
  // or a cancellation ended changes nothing.
  absl::Status CheckRunning(int64_t job_id) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) override;
  // NOT_FOUND for an unknown job.
  absl::Status CheckExists(int64_t job_id) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) override;
  absl::StatusOr<std::optional<int64_t>> JobOfRequestLocked(const std::string& request_id,
                                                            const std::string& spec)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status AppendEvent(int64_t job_id, int64_t time_ms, v1::JobEvent& event)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // As AppendEvent for each, all stamped `time_ms`.
  absl::Status AppendEvents(int64_t job_id, int64_t time_ms, absl::Span<v1::JobEvent> events)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) override;
  absl::StatusOr<std::vector<v1::GenerationRecord>> ReadGenerations(int64_t job_id,
                                                                    std::optional<int> generation)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status InsertAttempts(absl::Span<const AttemptRow> attempts)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) override;
  // Sets the job's updated_at.
  absl::Status TouchJob(int64_t job_id, int64_t time_ms)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) override;

  const std::string path_;
  absl::Mutex mu_;
  sqlite::Database db_ ABSL_GUARDED_BY(mu_);
  // Declared after db_, so finalized before it closes.
  std::unique_ptr<Statements> statements_ ABSL_GUARDED_BY(mu_);
  // On db_ under mu_, with this store as its PathStore::Jobs; declared after db_ too.
  PathStore paths_;
  absl::Status write_fault_ ABSL_GUARDED_BY(mu_);
  std::atomic<bool> writable_{true};
};

}  // namespace pumatune::store
