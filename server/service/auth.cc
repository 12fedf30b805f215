#include "server/service/auth.h"

#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "server/jobs/spec/printable_text.h"

namespace pumatune::server {
namespace {

// Compares every byte whatever the first difference, so that timing tells nothing of the token.
bool ConstantTimeEquals(const grpc::string_ref& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < b.size(); ++i) {
    diff |= static_cast<unsigned char>(b[i]) ^
            static_cast<unsigned char>(i < a.size() ? a.data()[i] : 0);
  }
  return diff == 0;
}

}  // namespace

grpc::Status TokenCheck::Check(const grpc::ServerContextBase& context) const {
  if (expected_.empty()) return grpc::Status::OK;
  const auto& metadata = context.client_metadata();
  auto it = metadata.find("authorization");
  if (it == metadata.end()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "missing authorization token");
  }
  if (!ConstantTimeEquals(it->second, expected_)) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "wrong authorization token");
  }
  return grpc::Status::OK;
}

absl::StatusOr<WorkerTokens> WorkerTokens::Parse(const std::string& text, const std::string& file) {
  WorkerTokens tokens;
  std::set<std::string> names, secrets;
  int number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || absl::StartsWith(line, "#")) continue;
    const std::vector<std::string> fields =
        absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    const std::string where = absl::StrCat("--worker-tokens: ", file, ":", number, ": ");
    if (fields.size() != 2) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, "expected NAME TOKEN, got ", fields.size(), " fields"));
    }
    if (const std::string why = WhyNotPrintable(fields[0], 200); !why.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(where, "name: ", why));
    }
    if (!names.insert(fields[0]).second) {
      return absl::InvalidArgumentError(absl::StrCat(where, "name '", fields[0], "' given twice"));
    }
    if (!secrets.insert(fields[1]).second) {
      return absl::InvalidArgumentError(absl::StrCat(where, "a token given twice"));
    }
    tokens.names_.emplace_back(fields[0], "Bearer " + fields[1]);
  }
  if (tokens.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--worker-tokens: ", file, " names no worker"));
  }
  return tokens;
}

absl::StatusOr<WorkerTokens> WorkerTokens::Load(const std::string& file) {
  std::ifstream in(file);
  if (!in) return absl::InvalidArgumentError(absl::StrCat("--worker-tokens: cannot read ", file));
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str(), file);
}

absl::StatusOr<std::string> WorkerTokens::NameOf(const grpc::ServerContext& context) const {
  const auto& metadata = context.client_metadata();
  auto it = metadata.find("authorization");
  if (it == metadata.end()) return absl::UnauthenticatedError("missing authorization token");
  const std::string* found = nullptr;
  for (const auto& [name, bearer] : names_) {
    if (ConstantTimeEquals(it->second, bearer)) found = &name;  // no early exit: constant time
  }
  if (found == nullptr) return absl::UnauthenticatedError("wrong authorization token");
  return *found;
}

}  // namespace pumatune::server
