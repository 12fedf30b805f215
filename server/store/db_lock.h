// One writer per database (issue 15): a coordinator holds an exclusive flock(2) on the SQLite file
// itself for as long as it runs, so that a second coordinator on the same file fails at start,
// whatever path or container names the file (the lock is on its inode). Who holds it, pid, host
// and start time, is written to FILE.owner beside it, for the second one's message.
#pragma once

#include <string>

#include "absl/status/statusor.h"

namespace pumatune::store {

class DbLock {
 public:
  // Creates `db_path` if it does not exist (an empty file is an empty SQLite database).
  // FAILED_PRECONDITION naming the holder when another process holds the lock.
  static absl::StatusOr<DbLock> Acquire(const std::string& db_path);

  DbLock(DbLock&& other) noexcept;
  DbLock& operator=(DbLock&&) = delete;
  DbLock(const DbLock&) = delete;
  // Releases the lock. Destroy it after the database is closed: closing a descriptor of the file
  // drops the process's POSIX locks on it, SQLite's too (SQLite's "How To Corrupt", 2.2).
  ~DbLock();

 private:
  DbLock(int fd, std::string owner_path) : fd_(fd), owner_path_(std::move(owner_path)) {}

  int fd_ = -1;
  std::string owner_path_;
};

}  // namespace pumatune::store
