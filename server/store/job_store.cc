// JobStore (job_store.h): opening and migrating the file, the statements of the jobs, job_events
// and submit_requests tables, the job writes and reads, and the JobRows that the sub-stores use.
// The write-fault tracking is in write_faults.cc.
#include "server/store/job_store.h"

#include <google/protobuf/util/time_util.h>

#include <limits>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "pumatune/v1/job_states.h"
#include "server/store/schema.h"
#include "server/store/sqlite/transaction.h"

namespace pumatune::store {
namespace {

using sqlite::Statement;

constexpr int64_t kBusyTimeoutMs = 5000;
constexpr int kDefaultPageSize = 50;
constexpr int kMaxPageSize = 1000;

// The jobs columns ReadJob reads, the last committed generation (NULL before the first), and
// the verification of the best (NULL without one): what GetJob tells of the sub-stores' tables
// without asking them.
constexpr absl::string_view kJobColumns =
    "SELECT id, spec, state, created_at, updated_at, reason, "
    "(SELECT MAX(generation) FROM generations AS g WHERE g.job_id = jobs.id), "
    "v.fitness, v.fitness_verify FROM jobs LEFT JOIN job_verifications AS v ON v.job_id = id ";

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

enum Query : int {
  kInsertJob,
  kUpdateState,
  kJobState,
  kSelectJob,
  kListJobs,
  kUnfinishedJobs,
  kInsertEvent,
  kTouchJob,
  kSelectRequest,
  kInsertRequest,
  kCountJobsByState,
  kRecentEvents,
  kQueryCount,
};

}  // namespace

// The prepared statements of the jobs, job_events and submit_requests tables, indexed by Query.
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
        // kInsertEvent
        "INSERT INTO job_events (job_id, seq, time, kind, message, state) "
        "SELECT ?1, COALESCE(MAX(seq), 0) + 1, ?2, ?3, ?4, ?5 FROM job_events WHERE job_id = ?1 "
        "RETURNING seq",
        // kTouchJob
        "UPDATE jobs SET updated_at = ?2 WHERE id = ?1",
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
    };
    absl::StatusOr<std::vector<Statement>> prepared = Statement::PrepareAll(db, sql);
    if (!prepared.ok()) return prepared.status();
    auto statements = std::make_unique<Statements>();
    statements->prepared = *std::move(prepared);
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
  if (absl::Status status = store->generations_.Prepare(); !status.ok()) return status;
  if (absl::Status status = store->results_.Prepare(); !status.ok()) return status;
  if (absl::Status status = store->workers_.Prepare(); !status.ok()) return status;
  if (absl::Status status = store->paths_.Prepare(); !status.ok()) return status;
  return store;
}

JobStore::JobStore(std::string path, sqlite::Database db, std::unique_ptr<Statements> statements)
    : path_(std::move(path)),
      db_(std::move(db)),
      statements_(std::move(statements)),
      generations_(&mu_, &db_, this),
      results_(&mu_, &db_, this),
      workers_(&mu_, &db_, this),
      paths_(&mu_, &db_, this) {}

JobStore::~JobStore() = default;

absl::StatusOr<int64_t> JobStore::CreateJob(const v1::JobSpec& spec, const std::string& request_id,
                                            bool* existed) {
  absl::MutexLock lock(&mu_);
  absl::StatusOr<int64_t> id = CreateJobLocked(spec, request_id, existed);
  if (!id.ok()) return Noted(id.status());
  return id;
}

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

absl::Status JobStore::SetState(int64_t job_id, v1::JobState state, absl::string_view reason,
                                v1::JobEvent* stored) {
  absl::MutexLock lock(&mu_);
  return Noted(SetStateLocked(job_id, state, reason, stored));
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

absl::Status JobStore::EndCommit(int64_t job_id, absl::Span<v1::JobEvent> events,
                                 absl::Span<const AttemptRow> attempts) {
  if (absl::Status status = workers_.InsertAttempts(attempts); !status.ok()) return status;
  const int64_t now = absl::ToUnixMillis(absl::Now());
  if (absl::Status status = AppendEvents(job_id, now, events); !status.ok()) return status;
  return TouchJob(job_id, now);
}

absl::Status JobStore::TouchJob(int64_t job_id, int64_t time_ms) {
  Statement& touch = (*statements_)[kTouchJob];
  Statement::Scope scope(touch);
  return touch.Bind(1, job_id).Bind(2, time_ms).Run();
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
  if (absl::Status status = generations_.ReadSummary(job); !status.ok()) return status;
  return job;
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

absl::StatusOr<std::optional<int64_t>> JobStore::LastGeneration(int64_t job_id) {
  Statement& select = (*statements_)[kSelectJob];
  Statement::Scope scope(select);
  absl::StatusOr<bool> row = select.Bind(1, job_id).Step();
  if (!row.ok()) return row.status();
  if (!*row) return NotFound(job_id);
  if (select.ColumnIsNull(6)) return std::optional<int64_t>();
  return std::optional<int64_t>(select.ColumnInt64(6));
}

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

}  // namespace pumatune::store
