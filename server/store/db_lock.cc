#include "server/store/db_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/time/clock.h"

namespace pumatune::store {
namespace {

std::string HostName() {
  char host[256] = {};
  if (gethostname(host, sizeof(host) - 1) != 0) return "an unknown host";
  return host;
}

std::string ReadOwner(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string owner(absl::StripTrailingAsciiWhitespace(text.str()));
  return owner.empty() ? "a process that did not say who it is" : owner;
}

}  // namespace

absl::StatusOr<DbLock> DbLock::Acquire(const std::string& db_path) {
  const int fd = open(db_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return absl::FailedPreconditionError(absl::StrCat("cannot open it: ", std::strerror(errno)));
  }
  const std::string owner_path = db_path + ".owner";
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    close(fd);
    if (error != EWOULDBLOCK) {
      return absl::FailedPreconditionError(absl::StrCat("cannot lock it: ", std::strerror(error)));
    }
    return absl::FailedPreconditionError(absl::StrCat(
        "in use by another coordinator, ", ReadOwner(owner_path),
        "; one coordinator per database (stop that one, or give this one another --db)"));
  }
  std::ofstream owner(owner_path, std::ios::trunc);
  owner << "pumatune-coordinator pid " << getpid() << " on host " << HostName() << " since "
        << absl::FormatTime("%Y-%m-%d %H:%M:%S UTC", absl::Now(), absl::UTCTimeZone()) << "\n";
  return DbLock(fd, owner_path);
}

DbLock::DbLock(DbLock&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), owner_path_(std::move(other.owner_path_)) {}

DbLock::~DbLock() {
  if (fd_ < 0) return;
  unlink(owner_path_.c_str());
  close(fd_);
}

}  // namespace pumatune::store
