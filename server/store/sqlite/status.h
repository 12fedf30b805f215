#pragma once

#include <optional>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace pumatune::store::sqlite {

// The error of a failed SQLite call: "<context>: <sqlite message> (SQLite code N)", with the
// extended result code N kept as a payload. BUSY and LOCKED map to UNAVAILABLE, a primary-key or
// unique violation to ALREADY_EXISTS, another constraint to FAILED_PRECONDITION, FULL to
// RESOURCE_EXHAUSTED, anything else to INTERNAL.
absl::Status SqliteError(int extended_code, absl::string_view context, absl::string_view message);

// The extended SQLite result code carried by `status`, if SqliteError made it.
std::optional<int> SqliteCode(const absl::Status& status);

}  // namespace pumatune::store::sqlite
