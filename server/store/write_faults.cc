// JobStore's write-fault tracking: every write of the JobStore and of its sub-stores
// (GenerationStore, ResultStore, WorkerStore, PathStore) passes its status to Noted, so that
// writable() tells whether the file could take the last write, and ProbeWrite tells when it can
// again.
#include <sqlite3.h>

#include <filesystem>

#include "absl/strings/str_cat.h"
#include "server/store/job_store.h"
#include "server/store/schema.h"
#include "server/store/sqlite/status.h"
#include "server/store/sqlite/transaction.h"
#include "worker/process/log.h"

namespace pumatune::store {

absl::Status JobStore::Noted(absl::Status status) {
  if (sqlite::IsStorageFault(status)) {
    if (write_fault_.ok()) {
      process::Log(absl::StrCat(status.message(), " (in: ", sqlite::SqliteContext(status), ")"));
    }
    write_fault_ = status;
    writable_ = false;
  }
  return status;
}

bool JobStore::writable() const { return writable_.load(); }

absl::Status JobStore::write_fault() {
  absl::MutexLock lock(&mu_);
  return write_fault_;
}

void JobStore::ReportFault(const absl::Status& status) {
  absl::MutexLock lock(&mu_);
  // A write's fault was noted when it happened, in the store's own words, which the status that
  // reached the caller may have wrapped ("recording failed: ..."); a read's fault is noted here.
  if (write_fault_.ok()) Noted(status).IgnoreError();
}

absl::Status JobStore::ProbeWrite() {
  absl::MutexLock lock(&mu_);
  if (sqlite::SqliteCode(write_fault_).value_or(0) == SQLITE_FULL) {
    const std::filesystem::path dir = std::filesystem::absolute(path_).parent_path();
    std::error_code error;
    const std::filesystem::space_info space = std::filesystem::space(dir, error);
    if (error || space.available < kMinFreeBytes) {
      return absl::UnavailableError(
          absl::StrCat("the database cannot be written now: ", error ? 0 : space.available,
                       " bytes free in ", dir.string(), ", waiting for ", kMinFreeBytes));
    }
  }
  // Rewriting the header's user_version (page 1) appends a page to the WAL: the smallest write.
  absl::Status status = [&] {
    absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(db_);
    if (!transaction.ok()) return transaction.status();
    if (absl::Status s = db_.Exec(absl::StrCat("PRAGMA user_version = ", kSchemaVersion));
        !s.ok()) {
      return s;
    }
    return transaction->Commit();
  }();
  if (!status.ok()) return Noted(status);
  write_fault_ = absl::OkStatus();
  writable_ = true;
  return status;
}

}  // namespace pumatune::store
