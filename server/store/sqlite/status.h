#pragma once

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace pumatune::store::sqlite {

// The error of a failed SQLite call, fit for a client: "<what failed>: <sqlite message> (SQLite
// code N)" and never the SQL text. What failed: "the database cannot be written now" (full,
// read-only), "... cannot be used now" (another storage fault), "the database file is damaged",
// or "the database refused the request". The extended result code N and `context` (the statement or
// call, for the coordinator's log) are kept as payloads.
//
// Codes: a storage fault (IsStorageFault) is UNAVAILABLE, since it goes away when the disk does;
// a primary-key or unique violation is ALREADY_EXISTS, another constraint FAILED_PRECONDITION, a
// damaged file DATA_LOSS, anything else INTERNAL.
absl::Status SqliteError(int extended_code, absl::string_view context, absl::string_view message);

// INTERNAL "the database refused the request: <what>", `context` (the statement) kept as
// SqliteError keeps it: for a statement that did not behave as its caller expects.
absl::Status SqliteInternal(absl::string_view what, absl::string_view context);

// The extended SQLite result code carried by `status`, if SqliteError made it.
std::optional<int> SqliteCode(const absl::Status& status);
// The statement or call that failed, if SqliteError made `status`; empty otherwise.
std::string SqliteContext(const absl::Status& status);

// True when `status` says the file cannot be written now: full, read-only, an I/O error, no
// permission, or locked by another connection past busy_timeout.
bool IsStorageFault(const absl::Status& status);

}  // namespace pumatune::store::sqlite
