// The validation half of JobStore (SCHEMA.md table job_validations): a succeeded MRAC job's best
// on the validation set, one row per run. Written once per job, so its statements are prepared
// per call.
#include <string>

#include "absl/strings/str_cat.h"
#include "server/store/job_store.h"
#include "server/store/sqlite/transaction.h"

namespace pumatune::store {

using sqlite::Statement;

absl::Status JobStore::RecordValidationLocked(int64_t job_id, const v1::Validation& validation) {
  absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(db_);
  if (!transaction.ok()) return transaction.status();
  if (absl::StatusOr<v1::JobState> state = StateOf(job_id); !state.ok()) return state.status();
  absl::StatusOr<Statement> clear =
      Statement::Prepare(db_, "DELETE FROM job_validations WHERE job_id = ?1");
  if (!clear.ok()) return clear.status();
  if (absl::Status status = clear->Bind(1, job_id).Run(); !status.ok()) return status;
  absl::StatusOr<Statement> insert = Statement::Prepare(
      db_,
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

absl::StatusOr<std::optional<v1::Validation>> JobStore::GetValidation(int64_t job_id) {
  absl::MutexLock lock(&mu_);
  if (absl::StatusOr<v1::JobState> state = StateOf(job_id); !state.ok()) return state.status();
  absl::StatusOr<Statement> select =
      Statement::Prepare(db_, "SELECT row FROM job_validations WHERE job_id = ?1 ORDER BY run");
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
