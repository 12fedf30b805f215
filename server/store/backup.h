// A consistent copy of a coordinator's database while it runs (issue 15: `pumatune backup`).
#pragma once

#include <string>

#include "absl/status/status.h"

namespace pumatune::store {

// Copies the SQLite file `source` into `destination` (replaced if present) with SQLite's online
// backup API (sqlite.org/backup.html), all pages in one step from a read-only connection of its
// own. In WAL mode that step is one read transaction: the copy is one committed state of the
// file, and the coordinator's writes go on meanwhile.
absl::Status BackupDatabase(const std::string& source, const std::string& destination);

}  // namespace pumatune::store
