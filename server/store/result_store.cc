// ResultStore (result_store.h): a job's verification (one row, its statement prepared once) and
// its validation (one row per run; written once per job, so its statements are prepared per
// call).
#include "server/store/result_store.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "server/store/sqlite/statement.h"
#include "server/store/sqlite/transaction.h"

namespace pumatune::store {
namespace {

using sqlite::Statement;

// A verification is verified when its fitnesses differ by at most this fraction.
constexpr double kVerifiedRelDiff = 0.01;

enum ResultQuery : int {
  kUpsertVerification,
  kResultQueryCount,
};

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

absl::Status ResultStore::Prepare() {
  // In ResultQuery order.
  const std::string sql[kResultQueryCount] = {
      // kUpsertVerification
      "INSERT OR REPLACE INTO job_verifications (job_id, fitness, fitness_verify) "
      "VALUES (?1, ?2, ?3)",
  };
  return PrepareStatements(sql);
}

absl::Status ResultStore::RecordVerification(int64_t job_id, double fitness,
                                             double fitness_verify) {
  absl::MutexLock lock(mu_);
  return rows_->Noted(RecordVerificationLocked(job_id, fitness, fitness_verify));
}

absl::Status ResultStore::RecordValidation(int64_t job_id, const v1::Validation& validation) {
  absl::MutexLock lock(mu_);
  return rows_->Noted(RecordValidationLocked(job_id, validation));
}

absl::Status ResultStore::RecordVerificationLocked(int64_t job_id, double fitness,
                                                   double fitness_verify) {
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  Statement& upsert = statement(kUpsertVerification);
  Statement::Scope scope(upsert);
  return upsert.Bind(1, job_id).Bind(2, fitness).Bind(3, fitness_verify).Run();
}

absl::Status ResultStore::RecordValidationLocked(int64_t job_id, const v1::Validation& validation) {
  absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(*db_);
  if (!transaction.ok()) return transaction.status();
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  absl::StatusOr<Statement> clear =
      Statement::Prepare(*db_, "DELETE FROM job_validations WHERE job_id = ?1");
  if (!clear.ok()) return clear.status();
  if (absl::Status status = clear->Bind(1, job_id).Run(); !status.ok()) return status;
  absl::StatusOr<Statement> insert = Statement::Prepare(
      *db_,
      "INSERT INTO job_validations (job_id, run, scenario, actuators, variant, J, diverged, row) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  if (!insert.ok()) return insert.status();
  for (int run = 0; run < validation.rows_size(); ++run) {
    const v1::ValidationRow& row = validation.rows(run);
    Statement::Scope scope(*insert);
    if (absl::Status status = insert->Bind(1, job_id)
                                  .Bind(2, static_cast<int64_t>(run))
                                  .BindText(3, row.scenario())
                                  .BindText(4, v1::ActuatorMode_Name(row.actuators()))
                                  .BindText(5, row.variant_name())
                                  .Bind(6, row.j())
                                  .Bind(7, static_cast<int64_t>(row.diverged() || row.stiff()))
                                  .BindBlob(8, row.SerializeAsString())
                                  .Run();
        !status.ok()) {
      return status;
    }
  }
  return transaction->Commit();
}

absl::StatusOr<std::optional<v1::Validation>> ResultStore::GetValidation(int64_t job_id) {
  absl::MutexLock lock(mu_);
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  absl::StatusOr<Statement> select =
      Statement::Prepare(*db_, "SELECT row FROM job_validations WHERE job_id = ?1 ORDER BY run");
  if (!select.ok()) return select.status();
  select->Bind(1, job_id);
  v1::Validation validation;
  while (true) {
    absl::StatusOr<bool> found = select->Step();
    if (!found.ok()) return found.status();
    if (!*found) break;
    if (!validation.add_rows()->ParseFromString(select->ColumnBlob(0))) {
      return absl::DataLossError(absl::StrCat("job ", job_id, ": validation row ",
                                              validation.rows_size() - 1, " does not parse"));
    }
  }
  if (validation.rows_size() == 0) return std::optional<v1::Validation>();
  return validation;
}

}  // namespace pumatune::store
