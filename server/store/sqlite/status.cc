#include "server/store/sqlite/status.h"

#include <sqlite3.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace pumatune::store::sqlite {
namespace {

constexpr absl::string_view kCodePayload = "type.pumatune.dev/sqlite.code";
constexpr absl::string_view kContextPayload = "type.pumatune.dev/sqlite.context";

bool IsStorageCode(int extended_code) {
  switch (extended_code & 0xFF) {
    case SQLITE_FULL:
    case SQLITE_IOERR:
    case SQLITE_READONLY:
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return true;
    default:
      return false;
  }
}

absl::StatusCode CanonicalCode(int extended_code) {
  if (IsStorageCode(extended_code)) return absl::StatusCode::kUnavailable;
  switch (extended_code) {
    case SQLITE_CONSTRAINT_PRIMARYKEY:
    case SQLITE_CONSTRAINT_UNIQUE:
      return absl::StatusCode::kAlreadyExists;
    default:
      break;
  }
  switch (extended_code & 0xFF) {
    case SQLITE_CONSTRAINT:
      return absl::StatusCode::kFailedPrecondition;
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return absl::StatusCode::kDataLoss;
    default:
      return absl::StatusCode::kInternal;
  }
}

absl::string_view WhatFailed(int extended_code) {
  if ((extended_code & 0xFF) == SQLITE_FULL || (extended_code & 0xFF) == SQLITE_READONLY) {
    return "the database cannot be written now";
  }
  if (IsStorageCode(extended_code)) return "the database cannot be used now";
  if ((extended_code & 0xFF) == SQLITE_CORRUPT || (extended_code & 0xFF) == SQLITE_NOTADB) {
    return "the database file is damaged";
  }
  return "the database refused the request";
}

}  // namespace

absl::Status SqliteError(int extended_code, absl::string_view context, absl::string_view message) {
  absl::Status status(
      CanonicalCode(extended_code),
      absl::StrCat(WhatFailed(extended_code), ": ", message, " (SQLite code ", extended_code, ")"));
  status.SetPayload(kCodePayload, absl::Cord(absl::StrCat(extended_code)));
  status.SetPayload(kContextPayload, absl::Cord(context));
  return status;
}

absl::Status SqliteInternal(absl::string_view what, absl::string_view context) {
  absl::Status status(absl::StatusCode::kInternal,
                      absl::StrCat("the database refused the request: ", what));
  status.SetPayload(kContextPayload, absl::Cord(context));
  return status;
}

std::optional<int> SqliteCode(const absl::Status& status) {
  const auto payload = status.GetPayload(kCodePayload);
  int code = 0;
  if (!payload || !absl::SimpleAtoi(std::string(*payload), &code)) return std::nullopt;
  return code;
}

std::string SqliteContext(const absl::Status& status) {
  const auto payload = status.GetPayload(kContextPayload);
  return payload ? std::string(*payload) : std::string();
}

bool IsStorageFault(const absl::Status& status) {
  const std::optional<int> code = SqliteCode(status);
  return code.has_value() && IsStorageCode(*code);
}

}  // namespace pumatune::store::sqlite
