#include "server/store/job_store.h"

#include <google/protobuf/util/time_util.h>

#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "pumatune/v1/job_states.h"
#include "server/store/doubles_blob.h"
#include "server/store/schema.h"
#include "server/store/sqlite/transaction.h"

namespace pumatune::store {
namespace {

using sqlite::Statement;

constexpr int64_t kBusyTimeoutMs = 5000;
constexpr int kDefaultPageSize = 50;
constexpr int kMaxPageSize = 1000;

// The jobs columns ReadJob reads, the last committed generation (NULL before the first), and
// the verification of the best (NULL without one).
constexpr absl::string_view kJobColumns =
    "SELECT id, spec, state, created_at, updated_at, reason, "
    "(SELECT MAX(generation) FROM generations AS g WHERE g.job_id = jobs.id), "
    "v.fitness, v.fitness_verify FROM jobs LEFT JOIN job_verifications AS v ON v.job_id = id ";

// A verification is verified when its fitnesses differ by at most this fraction.
constexpr double kVerifiedRelDiff = 0.01;

// "QUEUED" for JOB_STATE_QUEUED: the jobs.state and job_events.state text.
std::string StateText(v1::JobState state) {
  return std::string(absl::StripPrefix(v1::JobState_Name(state), "JOB_STATE_"));
}

absl::StatusOr<v1::JobState> ParseState(absl::string_view text) {
  v1::JobState state;
  if (!v1::JobState_Parse(absl::StrCat("JOB_STATE_", text), &state)) {
    return absl::DataLossError(absl::StrCat("jobs.state holds an unknown state '", text, "'"));
  }
  return state;
}

absl::StatusOr<std::string> KindText(v1::JobEventKind kind) {
  if (kind == v1::JOB_EVENT_KIND_UNSPECIFIED || !v1::JobEventKind_IsValid(kind)) {
    return absl::InvalidArgumentError(absl::StrCat("event kind must be set, got ", kind));
  }
  return std::string(absl::StripPrefix(v1::JobEventKind_Name(kind), "JOB_EVENT_KIND_"));
}

}  // namespace

v1::Verification MakeVerification(double fitness, double fitness_verify) {
  v1::Verification v;
  v.set_fitness(fitness);
  v.set_fitness_verify(fitness_verify);
  const double rel = fitness == fitness_verify
                         ? 0.0
                         : std::abs(fitness_verify - fitness) / std::abs(fitness_verify);
  v.set_rel_diff(rel);
  v.set_verified(rel <= kVerifiedRelDiff);
  return v;
}

namespace {

bool Allowed(v1::JobState from, v1::JobState to) {
  switch (from) {
    case v1::JOB_STATE_QUEUED:
      return to == v1::JOB_STATE_RUNNING || to == v1::JOB_STATE_FAILED ||
             to == v1::JOB_STATE_CANCELLED;
    case v1::JOB_STATE_RUNNING:
      return v1::IsFinal(to);
    default:
      return false;
  }
}

int64_t NowMs() { return absl::ToUnixMillis(absl::Now()); }

void SetTimestamp(int64_t ms, google::protobuf::Timestamp* out) {
  out->set_seconds(ms / 1000);
  out->set_nanos(static_cast<int32_t>(ms % 1000) * 1000000);
}

absl::Status NotFound(int64_t job_id) {
  return absl::NotFoundError(absl::StrCat("no job ", job_id));
}

absl::Status ValidateCommit(const v1::GenerationRecord& record,
                            absl::Span<const v1::Individual> individuals) {
  if (record.islands().empty()) {
    return absl::InvalidArgumentError("a generation record has at least one island");
  }
  for (int i = 0; i < record.islands_size(); ++i) {
    if (record.islands(i).island() != static_cast<uint32_t>(i)) {
      return absl::InvalidArgumentError(absl::StrCat("islands[", i, "].island must be ", i,
                                                     ", got ", record.islands(i).island()));
    }
  }
  for (size_t i = 0; i < individuals.size(); ++i) {
    if (individuals[i].generation() != record.generation()) {
      return absl::InvalidArgumentError(absl::StrCat("individuals[", i, "].generation must be ",
                                                     record.generation(), ", got ",
                                                     individuals[i].generation()));
    }
    if (individuals[i].island() >= static_cast<uint32_t>(record.islands_size())) {
      return absl::InvalidArgumentError(absl::StrCat("individuals[", i, "].island must be < ",
                                                     record.islands_size(), ", got ",
                                                     individuals[i].island()));
    }
  }
  for (int i = 0; i < record.migrations_size(); ++i) {
    if (record.migrations(i).generation() != record.generation()) {
      return absl::InvalidArgumentError(absl::StrCat("migrations[", i, "].generation must be ",
                                                     record.generation(), ", got ",
                                                     record.migrations(i).generation()));
    }
  }
  return absl::OkStatus();
}

enum Query : int {
  kInsertJob,
  kUpdateState,
  kJobState,
  kSelectJob,
  kListJobs,
  kUnfinishedJobs,
  kBestIndividual,
  kInsertEvent,
  kInsertGeneration,
  kInsertIndividual,
  kInsertMigration,
  kTouchJob,
  kSelectGenerations,
  kSelectMigrations,
  kSelectIndividuals,
  kUpsertWorker,
  kInsertAttempt,
  kUpsertVerification,
  kSelectRequest,
  kInsertRequest,
  kCountJobsByState,
  kRecentEvents,
  kPolishFrom,
  kQueryCount,
};

}  // namespace

// Every statement the store runs, prepared once, indexed by Query.
struct JobStore::Statements {
  std::vector<Statement> prepared;

  Statement& operator[](Query query) { return prepared[query]; }

  static absl::StatusOr<std::unique_ptr<Statements>> Prepare(sqlite::Database& db) {
    // In Query order.
    const std::string sql[kQueryCount] = {
        // kInsertJob
        "INSERT INTO jobs (name, spec, state, created_at, updated_at, reason, seed) "
        "VALUES (?1, ?2, 'QUEUED', ?3, ?3, '', ?4)",
        // kUpdateState
        "UPDATE jobs SET state = ?2, reason = ?3, updated_at = ?4 WHERE id = ?1",
        // kJobState
        "SELECT state FROM jobs WHERE id = ?1",
        // kSelectJob
        absl::StrCat(kJobColumns, "WHERE id = ?1"),
        // kListJobs
        absl::StrCat(kJobColumns,
                     "WHERE (?1 IS NULL OR state = ?1) AND (?2 IS NULL OR name = ?2) "
                     "AND (?3 IS NULL OR id < ?3) ORDER BY id DESC LIMIT ?4"),
        // kUnfinishedJobs
        absl::StrCat(kJobColumns, "WHERE state IN ('QUEUED', 'RUNNING') ORDER BY id"),
        // kBestIndividual
        "SELECT genome, fitness, generation, island, slot, id, diagnostics FROM individuals "
        "WHERE job_id = ?1 ORDER BY fitness, generation, island, slot LIMIT 1",
        // kInsertEvent
        "INSERT INTO job_events (job_id, seq, time, kind, message, state) "
        "SELECT ?1, COALESCE(MAX(seq), 0) + 1, ?2, ?3, ?4, ?5 FROM job_events WHERE job_id = ?1 "
        "RETURNING seq",
        // kInsertGeneration
        "INSERT INTO generations (job_id, generation, island, best, mean, worst, std, "
        "evaluations, wall_time_s, best_before_migration, step_size, cmaes_state, polish_state) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)",
        // kInsertIndividual
        "INSERT INTO individuals (job_id, generation, island, slot, id, genome, fitness, "
        "diagnostics) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
        // kInsertMigration
        "INSERT INTO migrations (job_id, generation, from_island, to_island, individual_id, "
        "replaced_id) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
        // kTouchJob
        "UPDATE jobs SET updated_at = ?2 WHERE id = ?1",
        // kSelectGenerations
        "SELECT generation, island, best, mean, worst, std, evaluations, wall_time_s, "
        "best_before_migration, step_size, cmaes_state, polish_state FROM generations WHERE "
        "job_id = ?1 AND "
        "(?2 IS NULL OR "
        "generation = ?2) "
        "ORDER BY generation, island",
        // kSelectMigrations
        "SELECT generation, from_island, to_island, individual_id, replaced_id FROM migrations "
        "WHERE job_id = ?1 AND (?2 IS NULL OR generation = ?2) ORDER BY generation, rowid",
        // kSelectIndividuals
        "SELECT island, slot, id, genome, fitness, diagnostics FROM individuals "
        "WHERE job_id = ?1 AND generation = ?2 ORDER BY island, slot",
        // kUpsertWorker
        "INSERT INTO workers (id, address, threads, connected_at, last_seen) "
        "VALUES (?1, ?2, ?3, ?4, ?4) ON CONFLICT (id) DO UPDATE SET last_seen = ?4",
        // kInsertAttempt: a late answer replaces the row of the attempt it answers.
        "INSERT OR REPLACE INTO evaluation_attempts (job_id, task_id, attempt, worker_id, "
        "started_at, finished_at, outcome) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
        // kUpsertVerification
        "INSERT OR REPLACE INTO job_verifications (job_id, fitness, fitness_verify) "
        "VALUES (?1, ?2, ?3)",
        // kSelectRequest
        "SELECT r.job_id, j.spec FROM submit_requests AS r JOIN jobs AS j ON j.id = r.job_id "
        "WHERE r.request_id = ?1",
        // kInsertRequest
        "INSERT INTO submit_requests (request_id, job_id) VALUES (?1, ?2)",
        // kCountJobsByState
        "SELECT state, COUNT(*) FROM jobs GROUP BY state",
        // kRecentEvents: the last ?2, oldest first.
        "SELECT seq, time, kind, message, state FROM (SELECT * FROM job_events WHERE job_id = ?1 "
        "ORDER BY seq DESC LIMIT ?2) ORDER BY seq",
        // kPolishFrom: NULL when no polish generation is stored. Without INDEXED BY the planner
        // takes the primary key, whose MIN scan reads every generation before the polish's.
        "SELECT MIN(generation) FROM generations INDEXED BY generations_polished "
        "WHERE job_id = ?1 AND polish_state IS NOT NULL",
    };
    auto statements = std::make_unique<Statements>();
    for (const std::string& text : sql) {
      absl::StatusOr<Statement> statement = Statement::Prepare(db, text);
      if (!statement.ok()) return statement.status();
      statements->prepared.push_back(*std::move(statement));
    }
    return statements;
  }
};

absl::StatusOr<std::unique_ptr<JobStore>> JobStore::Open(const std::string& path) {
  absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path);
  if (!db.ok()) return db.status();
  absl::StatusOr<std::string> mode = db->QueryText("PRAGMA journal_mode = WAL");
  if (!mode.ok()) return mode.status();
  if (*mode != "wal") {
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot use WAL mode, journal_mode is ", *mode));
  }
  if (absl::Status status =
          db->Exec(absl::StrCat("PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL; ",
                                "PRAGMA busy_timeout = ", kBusyTimeoutMs));
      !status.ok()) {
    return status;
  }
  // A file with damaged pages is refused before anything reads or writes it.
  absl::StatusOr<std::string> check = db->QueryText("PRAGMA quick_check");
  if (!check.ok() || *check != "ok") {
    return absl::DataLossError(
        absl::StrCat(path, " is corrupted (PRAGMA quick_check: ",
                     check.ok() ? *check : std::string(check.status().message()),
                     "); move it aside and restore a copy, or start a new file"));
  }
  if (absl::Status status = Migrate(*db); !status.ok()) return status;
  absl::StatusOr<std::unique_ptr<Statements>> statements = Statements::Prepare(*db);
  if (!statements.ok()) return statements.status();
  std::unique_ptr<JobStore> store(new JobStore(path, *std::move(db), *std::move(statements)));
  if (absl::Status status = store->paths_.Prepare(); !status.ok()) return status;
  return store;
}

JobStore::JobStore(std::string path, sqlite::Database db, std::unique_ptr<Statements> statements)
    : path_(std::move(path)),
      db_(std::move(db)),
      statements_(std::move(statements)),
      paths_(&mu_, &db_, this) {}

JobStore::~JobStore() = default;

absl::StatusOr<int64_t> JobStore::CreateJobLocked(const v1::JobSpec& spec,
                                                  const std::string& request_id, bool* existed) {
  std::string bytes;
  if (!spec.SerializeToString(&bytes)) return absl::InternalError("cannot serialize the JobSpec");
  if (existed != nullptr) *existed = false;
  absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(db_);
  if (!transaction.ok()) return transaction.status();
  if (!request_id.empty()) {
    absl::StatusOr<std::optional<int64_t>> known = JobOfRequestLocked(request_id, bytes);
    if (!known.ok()) return known.status();
    if (known->has_value()) {
      if (existed != nullptr) *existed = true;
      return **known;
    }
  }
  const int64_t now = NowMs();
  Statement& insert = (*statements_)[kInsertJob];
  Statement::Scope scope(insert);
  if (absl::Status status = insert.BindText(1, spec.name())
                                .BindBlob(2, bytes)
                                .Bind(3, now)
                                .Bind(4, static_cast<int64_t>(spec.seed()))
                                .Run();
      !status.ok()) {
    return status;
  }
  const int64_t job_id = db_.LastInsertRowid();
  if (!request_id.empty()) {
    Statement& remember = (*statements_)[kInsertRequest];
    Statement::Scope request_scope(remember);
    if (absl::Status status = remember.BindText(1, request_id).Bind(2, job_id).Run();
        !status.ok()) {
      return status;
    }
  }
  v1::JobEvent event;
  event.set_kind(v1::JOB_EVENT_KIND_STATE);
  event.set_state(v1::JOB_STATE_QUEUED);
  event.set_message("submitted");
  if (absl::Status status = AppendEvent(job_id, now, event); !status.ok()) return status;
  if (absl::Status status = transaction->Commit(); !status.ok()) return status;
  return job_id;
}

absl::StatusOr<std::optional<int64_t>> JobStore::JobOfRequest(const std::string& request_id,
                                                              const v1::JobSpec& spec) {
  std::string bytes;
  if (!spec.SerializeToString(&bytes)) return absl::InternalError("cannot serialize the JobSpec");
  absl::MutexLock lock(&mu_);
  return JobOfRequestLocked(request_id, bytes);
}

absl::StatusOr<std::optional<int64_t>> JobStore::JobOfRequestLocked(const std::string& request_id,
                                                                    const std::string& spec) {
  Statement& select = (*statements_)[kSelectRequest];
  Statement::Scope scope(select);
  absl::StatusOr<bool> row = select.BindText(1, request_id).Step();
  if (!row.ok()) return row.status();
  if (!*row) return std::optional<int64_t>();
  const int64_t job_id = select.ColumnInt64(0);
  if (select.ColumnBlob(1) != spec) {
    return absl::AlreadyExistsError(absl::StrCat("request_id '", request_id, "' was used for job ",
                                                 job_id, " with another spec"));
  }
  return std::optional<int64_t>(job_id);
}

absl::StatusOr<v1::Job> JobStore::GetJob(int64_t job_id) {
  absl::MutexLock lock(&mu_);
  Statement& select = (*statements_)[kSelectJob];
  Statement::Scope scope(select);
  absl::StatusOr<bool> row = select.Bind(1, job_id).Step();
  if (!row.ok()) return row.status();
  if (!*row) return NotFound(job_id);
  return ReadJob(select);
}

absl::Status JobStore::SetStateLocked(int64_t job_id, v1::JobState state, absl::string_view reason,
                                      v1::JobEvent* stored) {
  if (state == v1::JOB_STATE_UNSPECIFIED || !v1::JobState_IsValid(state)) {
    return absl::InvalidArgumentError(absl::StrCat("state must be set, got ", state));
  }
  absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(db_);
  if (!transaction.ok()) return transaction.status();
  absl::StatusOr<v1::JobState> from = StateOf(job_id);
  if (!from.ok()) return from.status();
  if (!Allowed(*from, state)) {
    return absl::FailedPreconditionError(absl::StrCat("job ", job_id, " cannot go from ",
                                                      StateText(*from), " to ", StateText(state)));
  }
  const int64_t now = NowMs();
  Statement& update = (*statements_)[kUpdateState];
  Statement::Scope scope(update);
  if (absl::Status status = update.Bind(1, job_id)
                                .BindText(2, StateText(state))
                                .BindText(3, reason)
                                .Bind(4, now)
                                .Run();
      !status.ok()) {
    return status;
  }
  v1::JobEvent event;
  event.set_kind(v1::JOB_EVENT_KIND_STATE);
  event.set_state(state);
  event.set_message(std::string(reason));
  if (absl::Status status = AppendEvent(job_id, now, event); !status.ok()) return status;
  if (absl::Status status = transaction->Commit(); !status.ok()) return status;
  if (stored != nullptr) *stored = std::move(event);
  return absl::OkStatus();
}

absl::Status JobStore::CommitGenerationLocked(const v1::GenerationRecord& record,
                                              absl::Span<const v1::Individual> individuals,
                                              absl::Span<v1::JobEvent> events,
                                              absl::Span<const AttemptRow> attempts) {
  if (absl::Status status = ValidateCommit(record, individuals); !status.ok()) return status;
  const int64_t job_id = record.job_id();
  const int64_t generation = record.generation();
  absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(db_);
  if (!transaction.ok()) return transaction.status();
  if (absl::Status s = CheckRunning(job_id); !s.ok()) return s;

  {
    Statement& select = (*statements_)[kSelectJob];
    Statement::Scope scope(select);
    absl::StatusOr<bool> row = select.Bind(1, job_id).Step();
    if (!row.ok()) return row.status();
    const int64_t next = select.ColumnIsNull(6) ? 0 : select.ColumnInt64(6) + 1;
    if (generation < next) {
      return absl::AlreadyExistsError(
          absl::StrCat("job ", job_id, " has generation ", generation, " committed already"));
    }
    if (generation > next) {
      return absl::FailedPreconditionError(
          absl::StrCat("job ", job_id, " commits generation ", next, " next, got ", generation));
    }
  }

  for (const v1::IslandStats& island : record.islands()) {
    Statement& insert = (*statements_)[kInsertGeneration];
    Statement::Scope scope(insert);
    // Absent states stay NULL (Reset leaves every parameter NULL).
    if (!island.cmaes_state().empty()) insert.BindBlob(12, EncodeDoubles(island.cmaes_state()));
    if (!island.polish_state().empty()) insert.BindBlob(13, EncodeDoubles(island.polish_state()));
    if (absl::Status status = insert.Bind(1, job_id)
                                  .Bind(2, generation)
                                  .Bind(3, static_cast<int64_t>(island.island()))
                                  .Bind(4, island.best())
                                  .Bind(5, island.mean())
                                  .Bind(6, island.worst())
                                  .Bind(7, island.std())
                                  .Bind(8, static_cast<int64_t>(island.evaluations()))
                                  .Bind(9, island.wall_time_s())
                                  .Bind(10, island.best_before_migration())
                                  .Bind(11, island.step_size())
                                  .Run();
        !status.ok()) {
      return status;
    }
  }
  for (const v1::Individual& individual : individuals) {
    Statement& insert = (*statements_)[kInsertIndividual];
    Statement::Scope scope(insert);
    if (absl::Status status = insert.Bind(1, job_id)
                                  .Bind(2, generation)
                                  .Bind(3, static_cast<int64_t>(individual.island()))
                                  .Bind(4, static_cast<int64_t>(individual.slot()))
                                  .Bind(5, static_cast<int64_t>(individual.id()))
                                  .BindBlob(6, EncodeDoubles(individual.genome()))
                                  .Bind(7, individual.fitness())
                                  .BindBlob(8, EncodeDoubles(individual.diagnostics()))
                                  .Run();
        !status.ok()) {
      return status;
    }
  }
  for (const v1::MigrationRecord& migration : record.migrations()) {
    Statement& insert = (*statements_)[kInsertMigration];
    Statement::Scope scope(insert);
    if (absl::Status status = insert.Bind(1, job_id)
                                  .Bind(2, generation)
                                  .Bind(3, static_cast<int64_t>(migration.from_island()))
                                  .Bind(4, static_cast<int64_t>(migration.to_island()))
                                  .Bind(5, static_cast<int64_t>(migration.individual_id()))
                                  .Bind(6, static_cast<int64_t>(migration.replaced_id()))
                                  .Run();
        !status.ok()) {
      return status;
    }
  }
  if (absl::Status status = InsertAttempts(attempts); !status.ok()) return status;
  const int64_t now = NowMs();
  if (absl::Status status = AppendEvents(job_id, now, events); !status.ok()) return status;
  if (absl::Status status = TouchJob(job_id, now); !status.ok()) return status;
  return transaction->Commit();
}

absl::Status JobStore::InsertAttempts(absl::Span<const AttemptRow> attempts) {
  for (const AttemptRow& a : attempts) {
    Statement& insert = (*statements_)[kInsertAttempt];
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

absl::Status JobStore::TouchJob(int64_t job_id, int64_t time_ms) {
  Statement& touch = (*statements_)[kTouchJob];
  Statement::Scope scope(touch);
  return touch.Bind(1, job_id).Bind(2, time_ms).Run();
}

absl::Status JobStore::RecordWorkerLocked(const std::string& worker_id, const std::string& address,
                                          int threads, absl::Time time) {
  Statement& upsert = (*statements_)[kUpsertWorker];
  Statement::Scope scope(upsert);
  return upsert.BindText(1, worker_id)
      .BindText(2, address)
      .Bind(3, static_cast<int64_t>(threads))
      .Bind(4, absl::ToUnixMillis(time))
      .Run();
}

absl::Status JobStore::RecordVerificationLocked(int64_t job_id, double fitness,
                                                double fitness_verify) {
  if (absl::StatusOr<v1::JobState> state = StateOf(job_id); !state.ok()) return state.status();
  Statement& upsert = (*statements_)[kUpsertVerification];
  Statement::Scope scope(upsert);
  return upsert.Bind(1, job_id).Bind(2, fitness).Bind(3, fitness_verify).Run();
}

absl::StatusOr<std::optional<v1::Individual>> JobStore::BestIndividual(int64_t job_id) {
  absl::MutexLock lock(&mu_);
  if (absl::StatusOr<v1::JobState> state = StateOf(job_id); !state.ok()) return state.status();
  Statement& best = (*statements_)[kBestIndividual];
  Statement::Scope scope(best);
  absl::StatusOr<bool> found = best.Bind(1, job_id).Step();
  if (!found.ok()) return found.status();
  if (!*found) return std::optional<v1::Individual>();
  absl::StatusOr<std::vector<double>> genome = DecodeDoubles(best.ColumnBlob(0));
  if (!genome.ok()) return genome.status();
  absl::StatusOr<std::vector<double>> diagnostics = DecodeDoubles(best.ColumnBlob(6));
  if (!diagnostics.ok()) return diagnostics.status();
  v1::Individual individual;
  individual.mutable_genome()->Assign(genome->begin(), genome->end());
  individual.set_fitness(best.ColumnDouble(1));
  individual.set_generation(static_cast<uint32_t>(best.ColumnInt64(2)));
  individual.set_island(static_cast<uint32_t>(best.ColumnInt64(3)));
  individual.set_slot(static_cast<uint32_t>(best.ColumnInt64(4)));
  individual.set_id(static_cast<uint64_t>(best.ColumnInt64(5)));
  individual.mutable_diagnostics()->Assign(diagnostics->begin(), diagnostics->end());
  return std::optional<v1::Individual>(std::move(individual));
}

absl::StatusOr<std::optional<int>> JobStore::LastCommittedGeneration(int64_t job_id) {
  absl::MutexLock lock(&mu_);
  Statement& select = (*statements_)[kSelectJob];
  Statement::Scope scope(select);
  absl::StatusOr<bool> row = select.Bind(1, job_id).Step();
  if (!row.ok()) return row.status();
  if (!*row) return NotFound(job_id);
  if (select.ColumnIsNull(6)) return std::optional<int>();
  return std::optional<int>(static_cast<int>(select.ColumnInt64(6)));
}

absl::StatusOr<StoredGeneration> JobStore::LoadGeneration(int64_t job_id, int generation) {
  absl::MutexLock lock(&mu_);
  if (absl::StatusOr<v1::JobState> state = StateOf(job_id); !state.ok()) return state.status();
  absl::StatusOr<std::vector<v1::GenerationRecord>> records = ReadGenerations(job_id, generation);
  if (!records.ok()) return records.status();
  if (records->empty()) {
    return absl::NotFoundError(
        absl::StrCat("job ", job_id, " has no generation ", generation, " committed"));
  }
  StoredGeneration stored{.record = std::move(records->front()), .individuals = {}};
  Statement& select = (*statements_)[kSelectIndividuals];
  Statement::Scope scope(select);
  select.Bind(1, job_id).Bind(2, static_cast<int64_t>(generation));
  for (;;) {
    absl::StatusOr<bool> row = select.Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    v1::Individual& individual = stored.individuals.emplace_back();
    individual.set_island(static_cast<uint32_t>(select.ColumnInt64(0)));
    individual.set_slot(static_cast<uint32_t>(select.ColumnInt64(1)));
    individual.set_id(static_cast<uint64_t>(select.ColumnInt64(2)));
    individual.set_generation(static_cast<uint32_t>(generation));
    absl::StatusOr<std::vector<double>> genome = DecodeDoubles(select.ColumnBlob(3));
    if (!genome.ok()) return genome.status();
    individual.mutable_genome()->Assign(genome->begin(), genome->end());
    individual.set_fitness(select.ColumnDouble(4));
    absl::StatusOr<std::vector<double>> diagnostics = DecodeDoubles(select.ColumnBlob(5));
    if (!diagnostics.ok()) return diagnostics.status();
    individual.mutable_diagnostics()->Assign(diagnostics->begin(), diagnostics->end());
  }
  return stored;
}

absl::StatusOr<JobPage> JobStore::ListJobs(const JobFilter& filter, const PageRequest& page) {
  const int page_size = page.page_size == 0 ? kDefaultPageSize : page.page_size;
  if (page_size < 0 || page_size > kMaxPageSize) {
    return absl::InvalidArgumentError(
        absl::StrCat("page_size must be in [0, ", kMaxPageSize, "], got ", page.page_size));
  }
  int64_t before_id = 0;
  if (!page.page_token.empty() && !absl::SimpleAtoi(page.page_token, &before_id)) {
    return absl::InvalidArgumentError(
        absl::StrCat("page_token is not one ListJobs returned: '", page.page_token, "'"));
  }
  absl::MutexLock lock(&mu_);
  Statement& list = (*statements_)[kListJobs];
  Statement::Scope scope(list);
  if (filter.state != v1::JOB_STATE_UNSPECIFIED) list.BindText(1, StateText(filter.state));
  if (!filter.name.empty()) list.BindText(2, filter.name);
  if (!page.page_token.empty()) list.Bind(3, before_id);
  list.Bind(4, static_cast<int64_t>(page_size) + 1);  // One more tells whether a page follows.
  absl::StatusOr<std::vector<v1::Job>> jobs = ReadJobs(list, page_size + 1);
  if (!jobs.ok()) return jobs.status();
  JobPage result;
  if (static_cast<int>(jobs->size()) > page_size) {
    jobs->pop_back();
    result.next_page_token = absl::StrCat(jobs->back().id());
  }
  result.jobs = *std::move(jobs);
  return result;
}

absl::StatusOr<std::vector<v1::GenerationRecord>> JobStore::GetGenerations(int64_t job_id) {
  absl::MutexLock lock(&mu_);
  if (absl::StatusOr<v1::JobState> state = StateOf(job_id); !state.ok()) return state.status();
  return ReadGenerations(job_id, std::nullopt);
}

absl::StatusOr<std::vector<v1::Job>> JobStore::UnfinishedJobs() {
  absl::MutexLock lock(&mu_);
  Statement& select = (*statements_)[kUnfinishedJobs];
  Statement::Scope scope(select);
  return ReadJobs(select, std::numeric_limits<int>::max());
}

absl::StatusOr<std::array<int64_t, 6>> JobStore::CountJobsByState() {
  absl::MutexLock lock(&mu_);
  Statement& select = (*statements_)[kCountJobsByState];
  Statement::Scope scope(select);
  std::array<int64_t, 6> counts{};
  while (true) {
    absl::StatusOr<bool> row = select.Step();
    if (!row.ok()) return row.status();
    if (!*row) return counts;
    absl::StatusOr<v1::JobState> state = ParseState(select.ColumnText(0));
    if (!state.ok()) return state.status();
    counts[*state] = select.ColumnInt64(1);
  }
}

absl::StatusOr<std::vector<v1::JobEvent>> JobStore::RecentEvents(int64_t job_id, int limit) {
  absl::MutexLock lock(&mu_);
  if (absl::Status s = CheckExists(job_id); !s.ok()) return s;
  Statement& select = (*statements_)[kRecentEvents];
  Statement::Scope scope(select);
  select.Bind(1, job_id).Bind(2, int64_t{limit});
  std::vector<v1::JobEvent> events;
  while (true) {
    absl::StatusOr<bool> row = select.Step();
    if (!row.ok()) return row.status();
    if (!*row) return events;
    v1::JobEvent& e = events.emplace_back();
    e.set_job_id(job_id);
    e.set_seq(static_cast<uint64_t>(select.ColumnInt64(0)));
    SetTimestamp(select.ColumnInt64(1), e.mutable_time());
    v1::JobEventKind kind = v1::JOB_EVENT_KIND_UNSPECIFIED;
    v1::JobEventKind_Parse(absl::StrCat("JOB_EVENT_KIND_", select.ColumnText(2)), &kind);
    e.set_kind(kind);
    e.set_message(select.ColumnText(3));
    if (!select.ColumnIsNull(4)) {
      absl::StatusOr<v1::JobState> state = ParseState(select.ColumnText(4));
      if (state.ok()) e.set_state(*state);
    }
  }
}

absl::StatusOr<StoreSettings> JobStore::Settings() {
  absl::MutexLock lock(&mu_);
  StoreSettings settings;
  absl::StatusOr<std::string> mode = db_.QueryText("PRAGMA journal_mode");
  if (!mode.ok()) return mode.status();
  settings.journal_mode = *mode;
  absl::StatusOr<int64_t> foreign_keys = db_.QueryInt64("PRAGMA foreign_keys");
  if (!foreign_keys.ok()) return foreign_keys.status();
  settings.foreign_keys = *foreign_keys != 0;
  absl::StatusOr<int64_t> busy_timeout = db_.QueryInt64("PRAGMA busy_timeout");
  if (!busy_timeout.ok()) return busy_timeout.status();
  settings.busy_timeout_ms = *busy_timeout;
  absl::StatusOr<int64_t> user_version = db_.QueryInt64("PRAGMA user_version");
  if (!user_version.ok()) return user_version.status();
  settings.user_version = *user_version;
  return settings;
}

absl::StatusOr<v1::Job> JobStore::ReadJob(Statement& row) {
  v1::Job job;
  job.set_id(row.ColumnInt64(0));
  if (!job.mutable_spec()->ParseFromString(row.ColumnBlob(1))) {
    return absl::DataLossError(absl::StrCat("job ", job.id(),
                                            " cannot be read: its stored spec (jobs.spec, ",
                                            row.ColumnBlob(1).size(), " bytes) is not a JobSpec"));
  }
  absl::StatusOr<v1::JobState> state = ParseState(row.ColumnText(2));
  if (!state.ok()) return state.status();
  job.set_state(*state);
  SetTimestamp(row.ColumnInt64(3), job.mutable_created_at());
  SetTimestamp(row.ColumnInt64(4), job.mutable_updated_at());
  job.set_reason(row.ColumnText(5));
  if (!row.ColumnIsNull(7))
    *job.mutable_verification() = MakeVerification(row.ColumnDouble(7), row.ColumnDouble(8));
  if (job.spec().has_path()) {
    if (absl::Status status = paths_.ReadSummary(job); !status.ok()) return status;
  }
  if (row.ColumnIsNull(6)) return job;
  job.set_generation(static_cast<uint32_t>(row.ColumnInt64(6)));
  if (absl::Status status = ReadPolishFrom(job); !status.ok()) return status;

  Statement& best = (*statements_)[kBestIndividual];
  Statement::Scope scope(best);
  absl::StatusOr<bool> found = best.Bind(1, job.id()).Step();
  if (!found.ok()) return found.status();
  if (!*found) return job;  // Generations stored without individuals.
  absl::StatusOr<std::vector<double>> genome = DecodeDoubles(best.ColumnBlob(0));
  if (!genome.ok()) return genome.status();
  job.mutable_best_genome()->Assign(genome->begin(), genome->end());
  job.set_best_fitness(best.ColumnDouble(1));
  return job;
}

absl::Status JobStore::ReadPolishFrom(v1::Job& job) {
  Statement& polish = (*statements_)[kPolishFrom];
  Statement::Scope scope(polish);
  absl::StatusOr<bool> found = polish.Bind(1, job.id()).Step();
  if (!found.ok()) return found.status();
  if (*found && !polish.ColumnIsNull(0)) {
    job.set_polish_from(static_cast<uint32_t>(polish.ColumnInt64(0)));
  }
  return absl::OkStatus();
}

v1::Job JobStore::DamagedJob(Statement& row, const absl::Status& damage) {
  v1::Job job;
  job.set_id(row.ColumnInt64(0));
  job.set_state(ParseState(row.ColumnText(2)).value_or(v1::JOB_STATE_UNSPECIFIED));
  SetTimestamp(row.ColumnInt64(3), job.mutable_created_at());
  SetTimestamp(row.ColumnInt64(4), job.mutable_updated_at());
  job.set_reason(row.ColumnText(5));
  job.set_damage(std::string(damage.message()));
  return job;
}

absl::StatusOr<std::vector<v1::Job>> JobStore::ReadJobs(Statement& rows, int limit) {
  std::vector<v1::Job> jobs;
  while (static_cast<int>(jobs.size()) < limit) {
    absl::StatusOr<bool> row = rows.Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    absl::StatusOr<v1::Job> job = ReadJob(rows);
    if (job.ok()) {
      jobs.push_back(*std::move(job));
    } else if (job.status().code() == absl::StatusCode::kDataLoss) {
      jobs.push_back(DamagedJob(rows, job.status()));  // One bad row spoils no other job.
    } else {
      return job.status();
    }
  }
  return jobs;
}

absl::Status JobStore::CheckRunning(int64_t job_id) {
  absl::StatusOr<v1::JobState> state = StateOf(job_id);
  if (!state.ok()) return state.status();
  if (*state == v1::JOB_STATE_RUNNING) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrCat(
      "job ", job_id, " is ", v1::JobState_Name(*state), ", not RUNNING: nothing is committed"));
}

absl::Status JobStore::CheckExists(int64_t job_id) { return StateOf(job_id).status(); }

absl::StatusOr<v1::JobState> JobStore::StateOf(int64_t job_id) {
  Statement& select = (*statements_)[kJobState];
  Statement::Scope scope(select);
  absl::StatusOr<bool> row = select.Bind(1, job_id).Step();
  if (!row.ok()) return row.status();
  if (!*row) return NotFound(job_id);
  return ParseState(select.ColumnText(0));
}

absl::Status JobStore::AppendEvent(int64_t job_id, int64_t time_ms, v1::JobEvent& event) {
  absl::StatusOr<std::string> kind = KindText(event.kind());
  if (!kind.ok()) return kind.status();
  Statement& insert = (*statements_)[kInsertEvent];
  Statement::Scope scope(insert);
  insert.Bind(1, job_id).Bind(2, time_ms).BindText(3, *kind).BindText(4, event.message());
  if (event.kind() == v1::JOB_EVENT_KIND_STATE) insert.BindText(5, StateText(event.state()));
  absl::StatusOr<bool> row = insert.Step();
  if (!row.ok()) return row.status();
  event.set_job_id(job_id);
  event.set_seq(static_cast<uint64_t>(insert.ColumnInt64(0)));
  *event.mutable_time() = google::protobuf::util::TimeUtil::MillisecondsToTimestamp(time_ms);
  return absl::OkStatus();
}

absl::Status JobStore::AppendEvents(int64_t job_id, int64_t time_ms,
                                    absl::Span<v1::JobEvent> events) {
  for (v1::JobEvent& event : events) {
    if (absl::Status status = AppendEvent(job_id, time_ms, event); !status.ok()) return status;
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<v1::GenerationRecord>> JobStore::ReadGenerations(
    int64_t job_id, std::optional<int> generation) {
  std::vector<v1::GenerationRecord> records;
  {
    Statement& select = (*statements_)[kSelectGenerations];
    Statement::Scope scope(select);
    select.Bind(1, job_id);
    if (generation) select.Bind(2, static_cast<int64_t>(*generation));
    for (;;) {
      absl::StatusOr<bool> row = select.Step();
      if (!row.ok()) return row.status();
      if (!*row) break;
      const auto g = static_cast<uint32_t>(select.ColumnInt64(0));
      if (records.empty() || records.back().generation() != g) {
        v1::GenerationRecord& record = records.emplace_back();
        record.set_job_id(job_id);
        record.set_generation(g);
      }
      v1::GenerationRecord& record = records.back();
      v1::IslandStats& island = *record.add_islands();
      island.set_island(static_cast<uint32_t>(select.ColumnInt64(1)));
      island.set_best(select.ColumnDouble(2));
      island.set_mean(select.ColumnDouble(3));
      island.set_worst(select.ColumnDouble(4));
      island.set_std(select.ColumnDouble(5));
      island.set_evaluations(static_cast<uint32_t>(select.ColumnInt64(6)));
      island.set_wall_time_s(select.ColumnDouble(7));
      island.set_best_before_migration(select.ColumnDouble(8));
      island.set_step_size(select.ColumnDouble(9));
      if (!select.ColumnIsNull(10)) {
        absl::StatusOr<std::vector<double>> cmaes = DecodeDoubles(select.ColumnBlob(10));
        if (!cmaes.ok()) return cmaes.status();
        island.mutable_cmaes_state()->Add(cmaes->begin(), cmaes->end());
      }
      if (!select.ColumnIsNull(11)) {
        absl::StatusOr<std::vector<double>> polish = DecodeDoubles(select.ColumnBlob(11));
        if (!polish.ok()) return polish.status();
        island.mutable_polish_state()->Add(polish->begin(), polish->end());
      }
      record.set_evaluations(record.evaluations() + island.evaluations());
    }
  }
  Statement& select = (*statements_)[kSelectMigrations];
  Statement::Scope scope(select);
  select.Bind(1, job_id);
  if (generation) select.Bind(2, static_cast<int64_t>(*generation));
  auto record = records.begin();
  for (;;) {
    absl::StatusOr<bool> row = select.Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    const auto g = static_cast<uint32_t>(select.ColumnInt64(0));
    while (record != records.end() && record->generation() < g) ++record;
    if (record == records.end() || record->generation() != g) {
      return absl::DataLossError(
          absl::StrCat("job ", job_id, " has migrations of generation ", g, " but no stats"));
    }
    v1::MigrationRecord& migration = *record->add_migrations();
    migration.set_generation(g);
    migration.set_from_island(static_cast<uint32_t>(select.ColumnInt64(1)));
    migration.set_to_island(static_cast<uint32_t>(select.ColumnInt64(2)));
    migration.set_individual_id(static_cast<uint64_t>(select.ColumnInt64(3)));
    migration.set_replaced_id(static_cast<uint64_t>(select.ColumnInt64(4)));
  }
  return records;
}

}  // namespace pumatune::store
