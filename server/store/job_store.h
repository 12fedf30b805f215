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
#include "absl/types/span.h"
#include "pumatune/v1/job.pb.h"
#include "server/store/attempt_row.h"
#include "server/store/generation_store.h"
#include "server/store/job_rows.h"
#include "server/store/path_store.h"
#include "server/store/result_store.h"
#include "server/store/sqlite/database.h"
#include "server/store/sqlite/statement.h"
#include "server/store/worker_store.h"

namespace pumatune::store {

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

// The connection's settings, as SQLite reports them.
struct StoreSettings {
  std::string journal_mode;  // "wal".
  bool foreign_keys = false;
  int64_t busy_timeout_ms = 0;
  int64_t user_version = 0;  // kSchemaVersion.
};

// The coordinator's SQLite history (SPEC 7 Storage; SCHEMA.md): the file, its one connection and
// its write-fault tracking, and the tables jobs, job_events and submit_requests; the other tables
// through a sub-store each, on the same connection, which reaches the job rows through JobRows:
// generations() (generation_store.h: a tuning job's generations, individuals and migrations),
// results() (result_store.h: the verification and validation of a job's best), workers()
// (worker_store.h: the workers and the evaluation attempts) and paths() (path_store.h: a path
// job's waypoints and track). WAL mode, foreign keys on, busy_timeout 5 s, synchronous NORMAL (a
// committed generation survives the process being killed; a power cut may lose the last few).
//
// Thread safety: every method may be called from any thread; a mutex inside serialises them, and
// those of the sub-stores, on the one connection; each store owns its prepared statements. A
// JobStore must be the file's only writer (SPEC 7: one writer); readers such as the sqlite3 shell
// may open the file meanwhile.
//
// Errors: NOT_FOUND for an unknown job, INVALID_ARGUMENT for malformed input, FAILED_PRECONDITION
// for a forbidden state transition; SQLite failures carry their code (sqlite::SqliteCode) and
// never the SQL text. A failed write changes nothing. A storage fault (sqlite::IsStorageFault:
// disk full, read-only, I/O error) is UNAVAILABLE and makes writable() false until ProbeWrite
// succeeds, whether the write was the JobStore's or one of its sub-stores'.
class JobStore final : private JobRows {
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

  // A job whose row does not decode is listed with Job.damage set (GetJob on it is DATA_LOSS).
  absl::StatusOr<JobPage> ListJobs(const JobFilter& filter, const PageRequest& page);

  // The QUEUED and RUNNING jobs, oldest first: what a restarted coordinator resumes.
  absl::StatusOr<std::vector<v1::Job>> UnfinishedJobs();

  // The job's last `limit` events, oldest first: kind, time, message and state (a generation's
  // record is not kept with its event). NOT_FOUND for an unknown job.
  absl::StatusOr<std::vector<v1::JobEvent>> RecentEvents(int64_t job_id, int limit);

  // How many jobs the store holds in each state, indexed by v1::JobState's number.
  absl::StatusOr<std::array<int64_t, 6>> CountJobsByState();

  absl::StatusOr<StoreSettings> Settings();

  // False since a write failed with a storage fault, until ProbeWrite succeeds (write_faults.cc).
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

  // A tuning job's GA history (generation_store.h): generations, individuals, migrations. A job's
  // Job carries its best individual and polish_from.
  GenerationStore& generations() { return generations_; }
  // The verification and validation of a job's best (result_store.h). A job's Job carries its
  // verification.
  ResultStore& results() { return results_; }
  // The workers and the evaluation attempts (worker_store.h); a commit's attempts go in with it.
  WorkerStore& workers() { return workers_; }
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
  // Returns `status`; a storage fault makes the store unwritable and is logged once.
  absl::Status Noted(absl::Status status) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) override;

  // The job of a kJobColumns row, with what the sub-stores read into it.
  absl::StatusOr<v1::Job> ReadJob(sqlite::Statement& row) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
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
  // From the job's row (kSelectJob), as GetJob reads Job.generation.
  absl::StatusOr<std::optional<int64_t>> LastGeneration(int64_t job_id)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) override;
  absl::StatusOr<std::optional<int64_t>> JobOfRequestLocked(const std::string& request_id,
                                                            const std::string& spec)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status AppendEvent(int64_t job_id, int64_t time_ms, v1::JobEvent& event)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // As AppendEvent for each, all stamped `time_ms`.
  absl::Status AppendEvents(int64_t job_id, int64_t time_ms, absl::Span<v1::JobEvent> events)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Sets the job's updated_at.
  absl::Status TouchJob(int64_t job_id, int64_t time_ms) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The attempts through WorkerStore's InsertAttempts, the table being the WorkerStore's.
  absl::Status EndCommit(int64_t job_id, absl::Span<v1::JobEvent> events,
                         absl::Span<const AttemptRow> attempts)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) override;

  const std::string path_;
  absl::Mutex mu_;
  sqlite::Database db_ ABSL_GUARDED_BY(mu_);
  // Declared after db_, so finalized before it closes.
  std::unique_ptr<Statements> statements_ ABSL_GUARDED_BY(mu_);
  // On db_ under mu_, with this store as their JobRows; declared after db_ too, so that their
  // statements are finalized before it closes.
  GenerationStore generations_;
  ResultStore results_;
  WorkerStore workers_;
  PathStore paths_;
  absl::Status write_fault_ ABSL_GUARDED_BY(mu_);
  std::atomic<bool> writable_{true};
};

}  // namespace pumatune::store
