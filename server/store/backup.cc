#include "server/store/backup.h"

#include <sqlite3.h>

#include "absl/strings/str_cat.h"
#include "server/store/sqlite/database.h"
#include "server/store/sqlite/status.h"

namespace pumatune::store {

absl::Status BackupDatabase(const std::string& source, const std::string& destination) {
  absl::StatusOr<sqlite::Database> from = sqlite::Database::Open(source, /*read_only=*/true);
  if (!from.ok()) return from.status();
  absl::StatusOr<sqlite::Database> to = sqlite::Database::Open(destination);
  if (!to.ok()) return to.status();
  sqlite3_backup* backup = sqlite3_backup_init(to->handle(), "main", from->handle(), "main");
  if (backup == nullptr) return to->Error(sqlite3_errcode(to->handle()), "backup init");
  const int step = sqlite3_backup_step(backup, -1);
  const int finish = sqlite3_backup_finish(backup);
  if (step != SQLITE_DONE) {
    return sqlite::SqliteError(step, "backup step", sqlite3_errstr(step));
  }
  if (finish != SQLITE_OK) return to->Error(finish, "backup finish");
  return absl::OkStatus();
}

}  // namespace pumatune::store
