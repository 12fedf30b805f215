#pragma once

#include "absl/status/status.h"
#include "server/store/sqlite/database.h"

namespace pumatune::store {

// PRAGMA user_version of a file with every migration applied (SCHEMA.md).
inline constexpr int kSchemaVersion = 11;

// Applies, each in its own transaction with its PRAGMA user_version, every numbered migration the
// file lacks. FAILED_PRECONDITION for a file from a newer pumatune (user_version too high).
absl::Status Migrate(sqlite::Database& db);

}  // namespace pumatune::store
