// The shared token of the coordinator and the worker (SPEC 7 Security): --token, else
// PUMATUNE_TOKEN, or the first line of --token-file, else PUMATUNE_TOKEN_FILE (a Docker secret,
// kept out of ps and of the environment); not both.
#pragma once

#include <fstream>
#include <optional>
#include <string>

#include "CLI/CLI.hpp"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "worker/flags/flag_or_env.h"

namespace pumatune::flags {

// gRPC's metadata values and our names: printable ASCII without spaces.
inline bool IsPrintableToken(absl::string_view value) {
  for (char c : value) {
    if (c < 0x21 || c > 0x7e) return false;
  }
  return true;
}

// The token, "" for none. `token` and `token_file` are what CLI11 stored for the two flags.
// INVALID_ARGUMENT naming the flag and the variable it came from for both at once, a file
// without a token on its first line, or a token that is not printable ASCII without spaces.
inline absl::StatusOr<std::string> ResolveToken(const CLI::App& app, const std::string& token,
                                                const std::string& token_file) {
  std::string resolved;
  const std::optional<Raw> given = Lookup(app, "--token", token, "PUMATUNE_TOKEN");
  if (given.has_value()) {
    if (!IsPrintableToken(given->value)) {
      return BadValue("--token", {"…", given->source}, "expected printable ASCII without spaces");
    }
    resolved = given->value;
  }
  const std::optional<Raw> file = Lookup(app, "--token-file", token_file, "PUMATUNE_TOKEN_FILE");
  if (!file.has_value() || file->value.empty()) return resolved;
  if (!resolved.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--token", SourceNote(*given),
                                                   " and --token-file", SourceNote(*file),
                                                   ": give one or neither"));
  }
  std::ifstream in(file->value);
  std::string first_line;
  if (!in || !std::getline(in, first_line) || first_line.empty()) {
    return BadValue("--token-file", *file,
                    "expected a readable file with the token on its first line");
  }
  if (!IsPrintableToken(first_line)) {
    return BadValue("--token-file", *file,
                    "expected printable ASCII without spaces on the file's first line");
  }
  return first_line;
}

}  // namespace pumatune::flags
