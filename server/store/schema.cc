#include "server/store/schema.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "pumatune/v1/job.pb.h"
#include "server/store/sqlite/statement.h"
#include "server/store/sqlite/transaction.h"
#include "worker/problems/spec_defaults.h"

namespace pumatune::store {
namespace {

// Migration i (1-based) takes a file from user_version i - 1 to i. Append; never edit one that
// has shipped. Times are Unix milliseconds; uint64 values (seeds, individual ids) are stored as
// the int64 of the same bits. SCHEMA.md documents every column.
constexpr std::array<absl::string_view, kSchemaVersion> kMigrations = {
    R"sql(
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  spec BLOB NOT NULL,
  state TEXT NOT NULL
    CHECK (state IN ('QUEUED', 'RUNNING', 'SUCCEEDED', 'FAILED', 'CANCELLED')),
  created_at INTEGER NOT NULL,
  updated_at INTEGER NOT NULL,
  reason TEXT NOT NULL DEFAULT '',
  seed INTEGER NOT NULL
);
CREATE INDEX jobs_by_state ON jobs (state, id);
CREATE INDEX jobs_by_name ON jobs (name, id);

CREATE TABLE job_events (
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  seq INTEGER NOT NULL,
  time INTEGER NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('STATE', 'GENERATION', 'MESSAGE')),
  message TEXT NOT NULL,
  state TEXT
    CHECK (state IN ('QUEUED', 'RUNNING', 'SUCCEEDED', 'FAILED', 'CANCELLED')),
  PRIMARY KEY (job_id, seq)
) WITHOUT ROWID;

CREATE TABLE generations (
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  generation INTEGER NOT NULL,
  island INTEGER NOT NULL,
  best REAL NOT NULL,
  mean REAL NOT NULL,
  worst REAL NOT NULL,
  std REAL NOT NULL,
  evaluations INTEGER NOT NULL,
  wall_time_s REAL NOT NULL,
  best_before_migration REAL NOT NULL,
  step_size REAL NOT NULL,
  PRIMARY KEY (job_id, generation, island)
) WITHOUT ROWID;

CREATE TABLE individuals (
  job_id INTEGER NOT NULL,
  generation INTEGER NOT NULL,
  island INTEGER NOT NULL,
  slot INTEGER NOT NULL,
  id INTEGER NOT NULL,
  genome BLOB NOT NULL,
  fitness REAL NOT NULL,
  diagnostics BLOB NOT NULL,
  PRIMARY KEY (job_id, generation, island, slot),
  FOREIGN KEY (job_id, generation, island) REFERENCES generations (job_id, generation, island)
) WITHOUT ROWID;
CREATE INDEX individuals_by_fitness ON individuals (job_id, fitness);

CREATE TABLE migrations (
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  generation INTEGER NOT NULL,
  from_island INTEGER NOT NULL,
  to_island INTEGER NOT NULL,
  individual_id INTEGER NOT NULL,
  replaced_id INTEGER NOT NULL
);
CREATE INDEX migrations_by_generation ON migrations (job_id, generation);

CREATE TABLE workers (
  id TEXT PRIMARY KEY,
  address TEXT NOT NULL,
  threads INTEGER NOT NULL,
  connected_at INTEGER NOT NULL,
  last_seen INTEGER NOT NULL
);

CREATE TABLE evaluation_attempts (
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  task_id INTEGER NOT NULL,
  attempt INTEGER NOT NULL,
  worker_id TEXT NOT NULL REFERENCES workers (id),
  started_at INTEGER NOT NULL,
  finished_at INTEGER,
  outcome TEXT NOT NULL
    CHECK (outcome IN ('PENDING', 'OK', 'ERROR', 'DEADLINE', 'DISCONNECTED', 'LATE')),
  PRIMARY KEY (job_id, task_id, attempt)
);
)sql",
    // 2: path jobs (SPEC 6): waypoints, their GAs' history, the tracked flange path, and
    // WAYPOINT events (SQLite cannot alter a CHECK, so job_events is rebuilt).
    R"sql(
CREATE TABLE job_events_2 (
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  seq INTEGER NOT NULL,
  time INTEGER NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('STATE', 'GENERATION', 'MESSAGE', 'WAYPOINT')),
  message TEXT NOT NULL,
  state TEXT
    CHECK (state IN ('QUEUED', 'RUNNING', 'SUCCEEDED', 'FAILED', 'CANCELLED')),
  PRIMARY KEY (job_id, seq)
) WITHOUT ROWID;
INSERT INTO job_events_2 SELECT job_id, seq, time, kind, message, state FROM job_events;
DROP TABLE job_events;
ALTER TABLE job_events_2 RENAME TO job_events;

CREATE TABLE path_waypoints (
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  point INTEGER NOT NULL,
  target_x REAL NOT NULL,
  target_y REAL NOT NULL,
  target_z REAL NOT NULL,
  theta BLOB NOT NULL,
  reached_x REAL NOT NULL,
  reached_y REAL NOT NULL,
  reached_z REAL NOT NULL,
  position_error REAL NOT NULL,
  kinetic_energy REAL NOT NULL,
  max_torque_ratio REAL NOT NULL,
  fitness REAL NOT NULL,
  generations INTEGER NOT NULL,
  evaluations INTEGER NOT NULL,
  within_tolerance INTEGER NOT NULL,
  wall_time_s REAL NOT NULL,
  PRIMARY KEY (job_id, point)
) WITHOUT ROWID;

CREATE TABLE path_generations (
  job_id INTEGER NOT NULL,
  point INTEGER NOT NULL,
  generation INTEGER NOT NULL,
  best REAL NOT NULL,
  mean REAL NOT NULL,
  evaluations INTEGER NOT NULL,
  PRIMARY KEY (job_id, point, generation),
  FOREIGN KEY (job_id, point) REFERENCES path_waypoints (job_id, point)
) WITHOUT ROWID;

CREATE TABLE path_tracking (
  job_id INTEGER PRIMARY KEY REFERENCES jobs (id),
  diverged INTEGER NOT NULL,
  t_stop REAL NOT NULL
);

CREATE TABLE path_track (
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  sample INTEGER NOT NULL,
  t REAL NOT NULL,
  desired_x REAL NOT NULL,
  desired_y REAL NOT NULL,
  desired_z REAL NOT NULL,
  actual_x REAL NOT NULL,
  actual_y REAL NOT NULL,
  actual_z REAL NOT NULL,
  deviation REAL NOT NULL,
  PRIMARY KEY (job_id, sample)
) WITHOUT ROWID;
)sql",
    R"sql(
CREATE TABLE job_verifications (
  job_id INTEGER PRIMARY KEY REFERENCES jobs (id),
  fitness REAL NOT NULL,
  fitness_verify REAL NOT NULL
);
)sql",
    R"sql(
CREATE TABLE job_validations (
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  run INTEGER NOT NULL,
  scenario TEXT NOT NULL,
  actuators TEXT NOT NULL,
  variant TEXT NOT NULL,
  J REAL NOT NULL,
  diverged INTEGER NOT NULL,
  row BLOB NOT NULL,
  PRIMARY KEY (job_id, run)
) WITHOUT ROWID;
)sql",
    R"sql(
ALTER TABLE generations ADD COLUMN cmaes_state BLOB;
ALTER TABLE generations ADD COLUMN polish_state BLOB;
)sql",
    // 6: REJECTED attempts, whose result failed its problem's check (server/pool/worker_pool.h);
    // SQLite cannot alter a CHECK, so evaluation_attempts is rebuilt.
    R"sql(
CREATE TABLE evaluation_attempts_6 (
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  task_id INTEGER NOT NULL,
  attempt INTEGER NOT NULL,
  worker_id TEXT NOT NULL REFERENCES workers (id),
  started_at INTEGER NOT NULL,
  finished_at INTEGER,
  outcome TEXT NOT NULL CHECK (outcome IN ('PENDING', 'OK', 'ERROR', 'DEADLINE', 'DISCONNECTED',
                                           'LATE', 'REJECTED')),
  PRIMARY KEY (job_id, task_id, attempt)
);
INSERT INTO evaluation_attempts_6 SELECT * FROM evaluation_attempts;
DROP TABLE evaluation_attempts;
ALTER TABLE evaluation_attempts_6 RENAME TO evaluation_attempts;
)sql",
    // 7: idempotent submission, a client's request id → the job it created.
    R"sql(
CREATE TABLE submit_requests (
  request_id TEXT PRIMARY KEY,
  job_id INTEGER NOT NULL REFERENCES jobs (id)
) WITHOUT ROWID;
)sql",
    // 8: Job.polish_from, the first generation holding a polish state, without a scan of the
    // job's generations.
    R"sql(
CREATE INDEX generations_polished ON generations (job_id, generation)
  WHERE polish_state IS NOT NULL;
)sql",
    // 9: no SQL; FillStoredSpecs rewrites the rows.
    "",
    // 10: the island's algorithm state, whatever its algorithm (server/ga/island_algorithm.h);
    // CMA-ES's, the one stateful algorithm before, keeps its bytes.
    R"sql(
ALTER TABLE generations RENAME COLUMN cmaes_state TO algorithm_state;
)sql",
    // 11: with a migration lag of 2 or more, the migrants an island sent and a resumed run needs
    // until they arrive (IslandStats.outbox).
    R"sql(
ALTER TABLE generations ADD COLUMN outbox BLOB;
)sql",
};

// Migration 9: every stored spec with its defaults filled in (problems::FillDefaults), as
// coordinators have stored them since submissions were filled, so that no read has to fill one.
// A spec that does not decode stays as it is: reading its job reports it (DATA_LOSS).
constexpr int kFilledSpecs = 9;

// The ids first, then one row at a time: no statement writes the table another is reading.
absl::Status FillStoredSpecs(sqlite::Database& db) {
  std::vector<int64_t> ids;
  {
    absl::StatusOr<sqlite::Statement> select =
        sqlite::Statement::Prepare(db, "SELECT id FROM jobs");
    if (!select.ok()) return select.status();
    for (absl::StatusOr<bool> row = select->Step(); !row.ok() || *row; row = select->Step()) {
      if (!row.ok()) return row.status();
      ids.push_back(select->ColumnInt64(0));
    }
  }
  absl::StatusOr<sqlite::Statement> select =
      sqlite::Statement::Prepare(db, "SELECT spec FROM jobs WHERE id = ?");
  if (!select.ok()) return select.status();
  absl::StatusOr<sqlite::Statement> update =
      sqlite::Statement::Prepare(db, "UPDATE jobs SET spec = ? WHERE id = ?");
  if (!update.ok()) return update.status();
  for (const int64_t id : ids) {
    select->Reset();
    absl::StatusOr<bool> row = select->Bind(1, id).Step();
    if (!row.ok()) return row.status();
    const std::string stored = select->ColumnBlob(0);
    select->Reset();
    v1::JobSpec spec;
    if (!spec.ParseFromString(stored)) continue;
    problems::FillDefaults(spec);
    std::string filled;
    if (!spec.SerializeToString(&filled)) return absl::InternalError("cannot serialize a JobSpec");
    if (filled == stored) continue;
    update->Reset();
    if (absl::Status s = update->BindBlob(1, filled).Bind(2, id).Run(); !s.ok()) return s;
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status Migrate(sqlite::Database& db) {
  absl::StatusOr<int64_t> version = db.QueryInt64("PRAGMA user_version");
  if (!version.ok()) return version.status();
  if (*version > kSchemaVersion) {
    return absl::FailedPreconditionError(absl::StrCat("the database has schema version ", *version,
                                                      ", newer than this pumatune's ",
                                                      kSchemaVersion));
  }
  for (int64_t next = *version + 1; next <= kSchemaVersion; ++next) {
    absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(db);
    if (!transaction.ok()) return transaction.status();
    if (absl::Status status = db.Exec(kMigrations[next - 1]); !status.ok()) return status;
    if (next == kFilledSpecs) {
      if (absl::Status status = FillStoredSpecs(db); !status.ok()) return status;
    }
    if (absl::Status status = db.Exec(absl::StrCat("PRAGMA user_version = ", next)); !status.ok()) {
      return status;
    }
    if (absl::Status status = transaction->Commit(); !status.ok()) return status;
  }
  return absl::OkStatus();
}

}  // namespace pumatune::store
