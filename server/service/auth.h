// The shared-token check of both services (SPEC 7 Security): when a token is configured, every
// call must carry `authorization: Bearer <token>`, compared in constant time. gRPC 1.51 drops call
// credentials on insecure channels and cannot set an AuthMetadataProcessor on insecure server
// credentials, so the handlers call this.
#pragma once

#include <grpcpp/grpcpp.h>

#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"

namespace pumatune::server {

class TokenCheck {
 public:
  // An empty token accepts every call.
  explicit TokenCheck(const std::string& token)
      : expected_(token.empty() ? "" : "Bearer " + token) {}

  // OK, or UNAUTHENTICATED without saying what was expected. For sync and callback calls alike.
  grpc::Status Check(const grpc::ServerContextBase& context) const;

 private:
  std::string expected_;
};

// Per-worker tokens (--worker-tokens FILE), so that workers are told apart by credential rather
// than by the names they give themselves: result verification asks a *distinct* worker, and a
// liar holding one token holds one name, hence one stream and one vote. Each line of the file is
// "NAME TOKEN"; blank lines and lines starting with '#' are skipped.
class WorkerTokens {
 public:
  WorkerTokens() = default;
  // INVALID_ARGUMENT naming FILE:LINE for a line that is not two fields, a name that is not
  // printable or longer than 200 bytes, or a name or token given twice.
  static absl::StatusOr<WorkerTokens> Parse(const std::string& text, const std::string& file);
  static absl::StatusOr<WorkerTokens> Load(const std::string& file);

  bool empty() const { return names_.empty(); }
  // The name the call's token was issued to; UNAUTHENTICATED, not saying which tokens exist,
  // otherwise. Every token is compared in constant time.
  absl::StatusOr<std::string> NameOf(const grpc::ServerContext& context) const;

 private:
  std::vector<std::pair<std::string, std::string>> names_;  // name, "Bearer TOKEN"
};

}  // namespace pumatune::server
