// Reading a file the CLI or a benchmark was given, with the errors a user can act on: the file's
// role and path, and why it cannot be read. One place, so every file argument fails alike.
#pragma once

#include <cstddef>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "nlohmann/json.hpp"

namespace pumatune::cli {

// Far above any file a job takes (the coordinator checks its own limits), far below a client's
// memory.
inline constexpr size_t kMaxTextFileBytes = 16 << 20;

// INVALID_ARGUMENT "<what> '<path>': <problem>": how every error about a file the user gave
// starts, whether it cannot be read or its content is wrong.
absl::Status FileError(const std::string& path, absl::string_view what, absl::string_view problem);

// The contents of the file at `path`. INVALID_ARGUMENT "<what> '<path>': cannot read (reason)"
// for a directory or a file that does not open, and for a file larger than kMaxTextFileBytes.
absl::StatusOr<std::string> ReadTextFile(const std::string& path, absl::string_view what);

// The file at `path` parsed as JSON; errors as ReadTextFile's, or "<what> '<path>': malformed
// JSON: " and nlohmann's message with the line and column (or the number that overflows a double).
absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path, absl::string_view what);

}  // namespace pumatune::cli
