// `pumatune backup FILE [--force]`: a consistent copy of the coordinator's database, taken while
// jobs run (Coordinator.Backup). It is written to FILE.partial, checked (its size, then SQLite's
// PRAGMA quick_check and its jobs counted on the copy itself) and only then renamed to FILE. A
// coordinator started with --db FILE resumes from it.
#include <sqlite3.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/commands/registry.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"

namespace pumatune::cli {
namespace {

struct BackupOptions {
  std::string file;
  bool force = false;
  ConnectionOptions connection;
};

// The copy's quick_check verdict and number of jobs, read with SQLite from the file itself.
absl::StatusOr<int64_t> CheckCopy(const std::string& path) {
  // immutable: a read that makes no -wal or -shm file beside the copy (the copy is in WAL mode,
  // as its source).
  const std::string uri = absl::StrCat("file:", path, "?immutable=1");
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(uri.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  const std::unique_ptr<sqlite3, int (*)(sqlite3*)> close(db, sqlite3_close);
  if (rc != SQLITE_OK) {
    return absl::DataLossError(absl::StrCat("the copy does not open: ", sqlite3_errstr(rc)));
  }
  std::string verdict;
  const auto first_column = [](void* out, int, char** values, char**) {
    *static_cast<std::string*>(out) = values[0] != nullptr ? values[0] : "";
    return 1;  // The first row is enough.
  };
  sqlite3_exec(db, "PRAGMA quick_check", first_column, &verdict, nullptr);
  if (verdict != "ok") {
    return absl::DataLossError(absl::StrCat("the copy fails PRAGMA quick_check: ", verdict));
  }
  std::string count;
  sqlite3_exec(db, "SELECT count(*) FROM jobs", first_column, &count, nullptr);
  if (count.empty()) return absl::DataLossError("the copy has no jobs table");
  return std::stoll(count);
}

absl::Status RunBackup(const BackupOptions& o) {
  if (!o.force && std::filesystem::exists(o.file)) {
    return absl::InvalidArgumentError(
        absl::StrCat("FILE: '", o.file, "' exists; remove it, choose another or pass --force"));
  }
  const absl::StatusOr<CoordinatorClient> client = CoordinatorClient::Open(o.connection);
  if (!client.ok()) return client.status();
  const std::string partial = o.file + ".partial";
  std::ofstream out(partial, std::ios::binary | std::ios::trunc);
  if (!out) return absl::InvalidArgumentError(absl::StrCat("FILE: cannot write '", partial, "'"));
  ServerStream<v1::BackupChunk> stream = client->Backup();
  v1::BackupChunk chunk;
  uint64_t received = 0, total = 0;
  while (stream.Read(chunk)) {
    total = chunk.total_bytes();
    received += chunk.data().size();
    out.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
  }
  const absl::Status status = stream.Finish();
  out.close();
  const auto fail = [&partial](absl::Status s) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    return s;
  };
  if (!status.ok()) return fail(client->connection().Error(status));
  if (!out) return fail(absl::UnavailableError(absl::StrCat("cannot write '", partial, "'")));
  if (received != total) {
    return fail(absl::DataLossError(
        absl::StrCat("the copy was cut short: ", received, " of ", total, " bytes")));
  }
  const absl::StatusOr<int64_t> jobs = CheckCopy(partial);
  if (!jobs.ok()) return fail(jobs.status());
  std::error_code renamed;
  std::filesystem::rename(partial, o.file, renamed);
  if (renamed) {
    return fail(absl::UnavailableError(
        absl::StrCat("cannot rename '", partial, "' to '", o.file, "': ", renamed.message())));
  }
  std::cout << "backed up " << *jobs << (*jobs == 1 ? " job" : " jobs") << " (" << total
            << " bytes, quick_check ok) to " << o.file << "\n";
  return absl::OkStatus();
}

}  // namespace

Command AddBackupCommand(CLI::App& app) {
  CLI::App* backup = app.add_subcommand("backup", "Copy the coordinator's database while jobs run");
  auto o = std::make_shared<BackupOptions>();
  backup->add_option("FILE", o->file, "Where the copy goes (start a coordinator with --db FILE)")
      ->required();
  backup->add_flag("--force", o->force, "Replace FILE if it exists");
  AddConnectionFlags(*backup, o->connection);
  return {backup, [o]() { return RunBackup(*o); }};
}

}  // namespace pumatune::cli
