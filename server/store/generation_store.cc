// GenerationStore (generation_store.h): the generation tables' statements, the generation commit,
// the reads a resume and the queries make, and the best individual and polish_from of a job.
#include "server/store/generation_store.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "server/store/doubles_blob.h"
#include "server/store/sqlite/statement.h"
#include "server/store/sqlite/transaction.h"

namespace pumatune::store {
namespace {

using sqlite::Statement;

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

enum GenerationQuery : int {
  kBestIndividual,
  kInsertGeneration,
  kInsertIndividual,
  kInsertMigration,
  kSelectGenerations,
  kSelectMigrations,
  kSelectIndividuals,
  kPolishFrom,
  kGenerationQueryCount,
};

}  // namespace

absl::Status GenerationStore::Prepare() {
  // In GenerationQuery order.
  const std::string sql[kGenerationQueryCount] = {
      // kBestIndividual
      "SELECT genome, fitness, generation, island, slot, id, diagnostics FROM individuals "
      "WHERE job_id = ?1 ORDER BY fitness, generation, island, slot LIMIT 1",
      // kInsertGeneration
      "INSERT INTO generations (job_id, generation, island, best, mean, worst, std, "
      "evaluations, wall_time_s, best_before_migration, step_size, algorithm_state, polish_state, "
      "outbox) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)",
      // kInsertIndividual
      "INSERT INTO individuals (job_id, generation, island, slot, id, genome, fitness, "
      "diagnostics) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
      // kInsertMigration
      "INSERT INTO migrations (job_id, generation, from_island, to_island, individual_id, "
      "replaced_id) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
      // kSelectGenerations
      "SELECT generation, island, best, mean, worst, std, evaluations, wall_time_s, "
      "best_before_migration, step_size, algorithm_state, polish_state, outbox FROM generations "
      "WHERE "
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
      // kPolishFrom: NULL when no polish generation is stored. Without INDEXED BY the planner
      // takes the primary key, whose MIN scan reads every generation before the polish's.
      "SELECT MIN(generation) FROM generations INDEXED BY generations_polished "
      "WHERE job_id = ?1 AND polish_state IS NOT NULL",
  };
  return PrepareStatements(sql);
}

absl::Status GenerationStore::CommitGeneration(const v1::GenerationRecord& record,
                                               absl::Span<const v1::Individual> individuals,
                                               absl::Span<v1::JobEvent> events,
                                               absl::Span<const AttemptRow> attempts) {
  absl::MutexLock lock(mu_);
  return rows_->Noted(CommitGenerationLocked(record, individuals, events, attempts));
}

absl::Status GenerationStore::CommitGenerationLocked(const v1::GenerationRecord& record,
                                                     absl::Span<const v1::Individual> individuals,
                                                     absl::Span<v1::JobEvent> events,
                                                     absl::Span<const AttemptRow> attempts) {
  if (absl::Status status = ValidateCommit(record, individuals); !status.ok()) return status;
  const int64_t job_id = record.job_id();
  const int64_t generation = record.generation();
  absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(*db_);
  if (!transaction.ok()) return transaction.status();
  if (absl::Status s = rows_->CheckRunning(job_id); !s.ok()) return s;

  {
    absl::StatusOr<std::optional<int64_t>> last = rows_->LastGeneration(job_id);
    if (!last.ok()) return last.status();
    const int64_t next = last->has_value() ? **last + 1 : 0;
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
    Statement& insert = statement(kInsertGeneration);
    Statement::Scope scope(insert);
    // Absent states stay NULL (Reset leaves every parameter NULL).
    if (!island.algorithm_state().empty())
      insert.BindBlob(12, EncodeDoubles(island.algorithm_state()));
    if (!island.polish_state().empty()) insert.BindBlob(13, EncodeDoubles(island.polish_state()));
    if (!island.outbox().empty()) insert.BindBlob(14, EncodeDoubles(island.outbox()));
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
    Statement& insert = statement(kInsertIndividual);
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
    Statement& insert = statement(kInsertMigration);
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
  if (absl::Status status = rows_->EndCommit(job_id, events, attempts); !status.ok()) return status;
  return transaction->Commit();
}

absl::StatusOr<std::optional<v1::Individual>> GenerationStore::BestIndividual(int64_t job_id) {
  absl::MutexLock lock(mu_);
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  Statement& best = statement(kBestIndividual);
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

absl::StatusOr<std::optional<int>> GenerationStore::LastCommittedGeneration(int64_t job_id) {
  absl::MutexLock lock(mu_);
  absl::StatusOr<std::optional<int64_t>> last = rows_->LastGeneration(job_id);
  if (!last.ok()) return last.status();
  if (!last->has_value()) return std::optional<int>();
  return std::optional<int>(static_cast<int>(**last));
}

absl::StatusOr<StoredGeneration> GenerationStore::LoadGeneration(int64_t job_id, int generation) {
  absl::MutexLock lock(mu_);
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  absl::StatusOr<std::vector<v1::GenerationRecord>> records = ReadGenerations(job_id, generation);
  if (!records.ok()) return records.status();
  if (records->empty()) {
    return absl::NotFoundError(
        absl::StrCat("job ", job_id, " has no generation ", generation, " committed"));
  }
  StoredGeneration stored{.record = std::move(records->front()), .individuals = {}};
  Statement& select = statement(kSelectIndividuals);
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

absl::StatusOr<std::vector<v1::GenerationRecord>> GenerationStore::GetGenerations(int64_t job_id) {
  absl::MutexLock lock(mu_);
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  return ReadGenerations(job_id, std::nullopt);
}

absl::Status GenerationStore::ReadSummary(v1::Job& job) {
  {
    Statement& polish = statement(kPolishFrom);
    Statement::Scope scope(polish);
    absl::StatusOr<bool> found = polish.Bind(1, job.id()).Step();
    if (!found.ok()) return found.status();
    if (*found && !polish.ColumnIsNull(0)) {
      job.set_polish_from(static_cast<uint32_t>(polish.ColumnInt64(0)));
    }
  }
  Statement& best = statement(kBestIndividual);
  Statement::Scope scope(best);
  absl::StatusOr<bool> found = best.Bind(1, job.id()).Step();
  if (!found.ok()) return found.status();
  if (!*found) return absl::OkStatus();  // Generations stored without individuals.
  absl::StatusOr<std::vector<double>> genome = DecodeDoubles(best.ColumnBlob(0));
  if (!genome.ok()) return genome.status();
  job.mutable_best_genome()->Assign(genome->begin(), genome->end());
  job.set_best_fitness(best.ColumnDouble(1));
  return absl::OkStatus();
}

absl::StatusOr<std::vector<v1::GenerationRecord>> GenerationStore::ReadGenerations(
    int64_t job_id, std::optional<int> generation) {
  std::vector<v1::GenerationRecord> records;
  {
    Statement& select = statement(kSelectGenerations);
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
        absl::StatusOr<std::vector<double>> state = DecodeDoubles(select.ColumnBlob(10));
        if (!state.ok()) return state.status();
        island.mutable_algorithm_state()->Add(state->begin(), state->end());
      }
      if (!select.ColumnIsNull(11)) {
        absl::StatusOr<std::vector<double>> polish = DecodeDoubles(select.ColumnBlob(11));
        if (!polish.ok()) return polish.status();
        island.mutable_polish_state()->Add(polish->begin(), polish->end());
      }
      if (!select.ColumnIsNull(12)) {
        absl::StatusOr<std::vector<double>> outbox = DecodeDoubles(select.ColumnBlob(12));
        if (!outbox.ok()) return outbox.status();
        island.mutable_outbox()->Add(outbox->begin(), outbox->end());
      }
      record.set_evaluations(record.evaluations() + island.evaluations());
    }
  }
  Statement& select = statement(kSelectMigrations);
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
