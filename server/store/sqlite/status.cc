#include "server/store/sqlite/status.h"

#include <sqlite3.h>

#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace pumatune::store::sqlite {
namespace {

constexpr absl::string_view kCodePayload = "type.pumatune.dev/sqlite.code";

absl::StatusCode CanonicalCode(int extended_code) {
  switch (extended_code) {
    case SQLITE_CONSTRAINT_PRIMARYKEY:
    case SQLITE_CONSTRAINT_UNIQUE:
      return absl::StatusCode::kAlreadyExists;
    default:
      break;
  }
  switch (extended_code & 0xFF) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return absl::StatusCode::kUnavailable;
    case SQLITE_CONSTRAINT:
      return absl::StatusCode::kFailedPrecondition;
    case SQLITE_FULL:
      return absl::StatusCode::kResourceExhausted;
    default:
      return absl::StatusCode::kInternal;
  }
}

}  // namespace

absl::Status SqliteError(int extended_code, absl::string_view context, absl::string_view message) {
  absl::Status status(CanonicalCode(extended_code),
                      absl::StrCat(context, ": ", message, " (SQLite code ", extended_code, ")"));
  status.SetPayload(kCodePayload, absl::Cord(absl::StrCat(extended_code)));
  return status;
}

std::optional<int> SqliteCode(const absl::Status& status) {
  const auto payload = status.GetPayload(kCodePayload);
  int code = 0;
  if (!payload || !absl::SimpleAtoi(std::string(*payload), &code)) return std::nullopt;
  return code;
}

}  // namespace pumatune::store::sqlite
