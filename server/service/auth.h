// The shared-token check of both services (SPEC 7 Security): when a token is configured, every
// call must carry `authorization: Bearer <token>`, compared in constant time. gRPC 1.51 drops call
// credentials on insecure channels and cannot set an AuthMetadataProcessor on insecure server
// credentials, so the handlers call this.
#pragma once

#include <grpcpp/grpcpp.h>

#include <string>

namespace pumatune::server {

class TokenCheck {
 public:
  // An empty token accepts every call.
  explicit TokenCheck(std::string token) : expected_(token.empty() ? "" : "Bearer " + token) {}

  // OK, or UNAUTHENTICATED without saying what was expected.
  grpc::Status Check(const grpc::ServerContext& context) const;

 private:
  std::string expected_;
};

}  // namespace pumatune::server
